# The paper's RCM-constrained scenario (sec. IV-A) for KC-2: Gen3 + 5-DOF
# hyper-redundant tool (11 joints), helix of eq. 22 with a 7 cm diameter,
# N = 100, orientation R_up (the paper's R_d). Keys: docs/scenarios.md.
description: "KC-2, RCM-constrained helix (paper sec. IV-A, eq. 22), R_up"
chain:
  urdf: ../urdf/kc2.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.406, -0.024, 0.415]  # m, base_link
  shaft_from: interface_link      # p_pre
  shaft_to: pitch_link_1          # p_post (first tool joint)
# rad, chain order joint_1..joint_7, joint_pitch_1..3, joint_yaw
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0]
# At q0 the tip points near R_down (25 deg away); the first point asks R_up,
# 163 deg away. From q0 the differential solvers (hqp, wqp, nsp) stop in a
# local minimum against the joint_4 and yaw limits (pose error 0.17), so every
# solver starts from one common solve of the first point from q0
# (docs/scenarios.md "start").
start: first_point
path:
  type: helix
  center: [0.476, -0.025, 0.264]  # p0, m
  radius: 0.035                   # A, m (7 cm diameter)
  points: 100                     # N
  orientation: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # R_up (rows), the paper's R_d
solver:
  # No gains: rcmik's defaults (rcmik/problems/settings.h; docs/scenarios.md "Gain
  # mapping"). The budgets below are the authors' benchmark settings.
  dt: 1.0              # s
  max_error: 1.0e-5    # pose error |log6| to converge
  rcm_error_max: 1.0e-5  # m
  max_iterations: 10000  # per path point
  max_time_ms: 10.0      # per path point
  manipulability: true   # optimise manipulability (the paper's "with optimization")
