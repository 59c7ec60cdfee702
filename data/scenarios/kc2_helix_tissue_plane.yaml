# A tissue plane under KC-2's RCM helix (issue 12): kc2_helix_rcm (same
# chain, trocar, start and path) with a distance constraint that keeps the
# tip (link_ee) on the free side of the plane z = 0.279 m (normal +z, min 0).
# The helix runs z = 0.264..0.304 m (eq. 22: 0.01 s, s = 4 i / N), so its
# first 1.5 turns (points 0-37) lie below the plane: there the constraint
# must win over the pose (those points cannot converge, the tip slides on
# the plane), above it every point converges as in kc2_helix_rcm. Tests the
# inequality at every level and the velocity damper. Keys: docs/scenarios.md.
description: "KC-2, RCM helix whose lower turns pass below a tissue plane the tip may not cross"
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
constraints:
  # The tip stays above the tissue plane z = 0.279 m (base_link).
  - {type: distance, frame: link_ee, plane: {point: [0, 0, 0.279], normal: [0, 0, 1]}, min: 0}
