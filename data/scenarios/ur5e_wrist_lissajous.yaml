# Robot test set (issue 10): UR5e + pitch/yaw wrist tool (8 joints).
# No RCM; Lissajous curve (eq. 23) with (A, B, C) = (0.02, 0.02, 0.01) m around the tip
# position at q0, constant orientation = the tip rotation at q0
# (orthonormalised, 12 digits). No solver section: every gain and budget is
# rcmik's default (rcmik/problems/settings.h). Chain and source: docs/chains.md.
# Keys: docs/scenarios.md.
description: "ur5e_wrist: unconstrained Lissajous, (0.02, 0.02, 0.01) m, default solver settings"
chain:
  urdf: ../urdf/ur5e_wrist.urdf
  base: base_link
  tip: link_ee
# no rcm section: unconstrained
# chain order: joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_pitch, joint_yaw
q0: [3.03, -1.91, 1.78, -1.65, -1.49, 0.3, 0.1, -0.1]
path:
  type: lissajous
  center: [0.452085, 0.118716, 0.220250]  # m: link_ee at q0
  amplitudes: [0.02, 0.02, 0.01]
  points: 50
  orientation: [[-0.345214632152, -0.339723669871, -0.874879812247], [-0.909595594506, -0.108550940183, 0.401064268965], [-0.231220051474, 0.934240077022, -0.271537780579]]
