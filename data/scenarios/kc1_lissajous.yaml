# The paper's unconstrained scenario (sec. IV-B) for KC-1: no RCM, Lissajous
# curve of eq. 23 with (A, B, C) = (0.04, 0.04, 0.02) m, N = 100,
# orientation R_down. The paper's text gives R_up for this scenario, but with
# R_down (the orientation the authors pair with KC-1, as in kc1_helix_rcm.yaml)
# hqp without optimisation reproduces Table III's KC-1 column (avg m 0.385,
# max 0.419 against 0.383, 0.416; R_up gives 0.182, 0.206): docs/scenarios.md
# "Orientation of kc1_lissajous". Keys: docs/scenarios.md.
description: "KC-1, unconstrained Lissajous (paper sec. IV-B, eq. 23), R_down"
chain:
  urdf: ../urdf/kc1.urdf
  base: base_link
  tip: link_ee
# no rcm section: unconstrained
# rad, chain order joint_1..joint_7, joint_pitch, joint_yaw
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]
path:
  type: lissajous
  center: [0.468, -0.024, 0.279]   # p0, m
  amplitudes: [0.04, 0.04, 0.02]   # (A, B, C), m
  points: 100                      # N
  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]  # R_down (rows)
solver:
  # No gains: rcmik's defaults (rcmik/problems/settings.h; docs/scenarios.md "Gain
  # mapping"). The budgets below are the authors' benchmark settings.
  dt: 1.0              # s
  max_error: 1.0e-5    # pose error |log6| to converge
  rcm_error_max: 1.0e-5  # m
  max_iterations: 10000  # per path point
  max_time_ms: 10.0      # per path point
  manipulability: true   # optimise manipulability (the paper's "with optimization")
