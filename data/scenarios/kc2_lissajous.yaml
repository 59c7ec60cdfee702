# The paper's unconstrained scenario (sec. IV-B) for KC-2: no RCM, Lissajous
# curve of eq. 23 with (A, B, C) = (0.04, 0.04, 0.02) m, N = 100,
# orientation R_up. Keys: docs/scenarios.md.
description: "KC-2, unconstrained Lissajous (paper sec. IV-B, eq. 23), R_up"
chain:
  urdf: ../urdf/kc2.urdf
  base: base_link
  tip: link_ee
# no rcm section: unconstrained
# rad, chain order joint_1..joint_7, joint_pitch_1..3, joint_yaw
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0]
path:
  type: lissajous
  center: [0.476, -0.025, 0.264]   # p0, m
  amplitudes: [0.04, 0.04, 0.02]   # (A, B, C), m
  points: 100                      # N
  orientation: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # R_up (rows)
solver:
  # No gains: rcmik's defaults (rcmik/problems/settings.h; docs/scenarios.md "Gain
  # mapping"). The budgets below are the authors' benchmark settings.
  dt: 1.0              # s
  max_error: 1.0e-5    # pose error |log6| to converge
  rcm_error_max: 1.0e-5  # m
  max_iterations: 10000  # per path point
  max_time_ms: 10.0      # per path point
  manipulability: true   # optimise manipulability (the paper's "with optimization")
