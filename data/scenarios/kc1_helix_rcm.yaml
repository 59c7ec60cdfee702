# The paper's RCM-constrained scenario (sec. IV-A) for KC-1: Gen3 + 3-DOF
# wrist tool (9 joints), helix of eq. 22 with a 7 cm diameter, N = 100.
# KC-1 uses R_down: its +-90 deg wrist cannot reach R_up with the RCM
# (docs/scenarios.md). Keys: docs/scenarios.md.
description: "KC-1, RCM-constrained helix (paper sec. IV-A, eq. 22), R_down"
chain:
  urdf: ../urdf/kc1.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.406, -0.024, 0.415]  # m, base_link
  shaft_from: interface_link      # p_pre
  shaft_to: pitch_link            # p_post (first tool joint)
# rad, chain order joint_1..joint_7, joint_pitch, joint_yaw
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]
path:
  type: helix
  center: [0.468, -0.024, 0.279]  # p0, m
  radius: 0.035                   # A, m (7 cm diameter)
  points: 100                     # N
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
