# Robot test set (issue 10): KUKA LBR iiwa 14 R820 + prismatic insertion + roll/pitch/yaw/pitch wrist (12 joints).
# RCM-constrained helix (eq. 22) of 1 cm radius around the tip position at q0, constant
# orientation = the tip rotation at q0 (orthonormalised, 12 digits). The
# trocar is the point halfway along the shaft (interface_link -> roll_link)
# at q0, rounded to 1 um: the shaft passes 0.0004 mm from it at q0.
# No solver section: every gain and budget is rcmik's default
# (rcmik/problems/settings.h). Chain and source: docs/chains.md. Keys: docs/scenarios.md.
description: "iiwa_insertion: RCM-constrained helix, A = 1 cm, default solver settings"
chain:
  urdf: ../urdf/iiwa_insertion.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.539829, 0.096396, 0.419532]  # m, base_link
  shaft_from: interface_link  # p_pre
  shaft_to: roll_link  # p_post (first tool joint)
# chain order: joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7, joint_insertion, joint_roll, joint_pitch_1, joint_yaw, joint_pitch_2
q0: [0.93, 0.4, -1.13, -1.23, 0.4, 1.6, 0.28, 0.07, 0.1, 0.1, 0.1, 0.1]
path:
  type: helix
  center: [0.565044, 0.095336, 0.247826]  # m: link_ee at q0
  radius: 0.01
  points: 50
  orientation: [[-0.839907039442, 0.250243212517, -0.481595784539], [0.454988289860, -0.159093884414, -0.876170526800], [-0.295874671419, -0.955022235621, 0.019766342139]]
