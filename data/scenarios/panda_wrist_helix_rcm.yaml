# Robot test set (issue 10): Franka Emika Panda + pitch/yaw wrist tool (9 joints).
# RCM-constrained helix (eq. 22) of 1 cm radius around the tip position at q0, constant
# orientation = the tip rotation at q0 (orthonormalised, 12 digits). The
# trocar is the point halfway along the shaft (interface_link -> pitch_link)
# at q0, rounded to 1 um: the shaft passes 0.0004 mm from it at q0.
# No solver section: every gain and budget is rcmik's default
# (rcmik/problems/settings.h). Chain and source: docs/chains.md. Keys: docs/scenarios.md.
description: "panda_wrist: RCM-constrained helix, A = 1 cm, default solver settings"
chain:
  urdf: ../urdf/panda_wrist.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.418169, 0.090714, 0.412461]  # m, base_link
  shaft_from: interface_link  # p_pre
  shaft_to: pitch_link  # p_post (first tool joint)
# chain order: joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7, joint_pitch, joint_yaw
q0: [0.08, -0.59, 0.1, -2.28, 0.07, 1.89, 0.8, 0.1, -0.1]
path:
  type: helix
  center: [0.450493, 0.100996, 0.249636]  # m: link_ee at q0
  radius: 0.01
  points: 50
  orientation: [[0.806790119995, -0.170165435043, -0.565803346574], [-0.590053366257, -0.182711857004, -0.786418083642], [0.030442195177, 0.968328509353, -0.247816808805]]
