# KC-2 with the RCM tracking a path read from a CSV file: the first 10 poses
# of the kc2_helix_rcm.yaml helix (eq. 22, N = 100, R_up), as
# x,y,z,qw,qx,qy,qz rows. An example of path.type csv; not a paper scenario.
description: "KC-2, RCM-constrained, first 10 helix poses read from a CSV file"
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
# as kc2_helix_rcm.yaml: from q0 the 163 deg reorientation of the first pose is a
# local minimum for the differential solvers (docs/scenarios.md)
start: first_point
path:
  type: csv
  file: ../paths/example_path.csv  # relative to this file
solver:
  # No gains: rcmik's defaults (rcmik/problems/settings.h; docs/scenarios.md "Gain
  # mapping"). The budgets below are the authors' benchmark settings.
  dt: 1.0              # s
  max_error: 1.0e-5    # pose error |log6| to converge
  rcm_error_max: 1.0e-5  # m
  max_iterations: 10000  # per path point
  max_time_ms: 10.0      # per path point
  manipulability: true   # optimise manipulability (the paper's "with optimization")
