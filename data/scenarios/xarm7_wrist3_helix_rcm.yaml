# Robot test set (issue 10): UFACTORY xArm 7 + pitch/yaw/roll wrist tool (10 joints).
# RCM-constrained helix (eq. 22) of 1 cm radius around the tip position at q0, constant
# orientation = the tip rotation at q0 (orthonormalised, 12 digits). The
# trocar is the point halfway along the shaft (interface_link -> pitch_link)
# at q0, rounded to 1 um: the shaft passes 0.0005 mm from it at q0.
# No solver section: every gain and budget is rcmik's default
# (rcmik/problems/settings.h). Chain and source: docs/chains.md. Keys: docs/scenarios.md.
description: "xarm7_wrist3: RCM-constrained helix, A = 1 cm, default solver settings"
chain:
  urdf: ../urdf/xarm7_wrist3.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.396711, 0.089828, 0.319342]  # m, base_link
  shaft_from: interface_link  # p_pre
  shaft_to: pitch_link  # p_post (first tool joint)
# chain order: joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7, joint_pitch, joint_yaw, joint_roll
q0: [-0.2, -0.44, 0.34, 0.91, 0.2, 1.13, -0.01, 0.1, -0.1, 0.1]
path:
  type: helix
  center: [0.422084, 0.101701, 0.180855]  # m: link_ee at q0
  radius: 0.01
  points: 50
  orientation: [[0.996049367474, -0.008862349857, 0.088357887649], [-0.022547736907, -0.987638670332, 0.155117556793], [0.085890960614, -0.156497014732, -0.983936698810]]
