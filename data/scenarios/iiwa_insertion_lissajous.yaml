# Robot test set (issue 10): KUKA LBR iiwa 14 R820 + prismatic insertion + roll/pitch/yaw/pitch wrist (12 joints).
# No RCM; Lissajous curve (eq. 23) with (A, B, C) = (0.02, 0.02, 0.01) m around the tip
# position at q0, constant orientation = the tip rotation at q0
# (orthonormalised, 12 digits). No solver section: every gain and budget is
# rcmik's default (rcmik/problems/settings.h). Chain and source: docs/chains.md.
# Keys: docs/scenarios.md.
description: "iiwa_insertion: unconstrained Lissajous, (0.02, 0.02, 0.01) m, default solver settings"
chain:
  urdf: ../urdf/iiwa_insertion.urdf
  base: base_link
  tip: link_ee
# no rcm section: unconstrained
# chain order: joint_1, joint_2, joint_3, joint_4, joint_5, joint_6, joint_7, joint_insertion, joint_roll, joint_pitch_1, joint_yaw, joint_pitch_2
q0: [0.93, 0.4, -1.13, -1.23, 0.4, 1.6, 0.28, 0.07, 0.1, 0.1, 0.1, 0.1]
path:
  type: lissajous
  center: [0.565044, 0.095336, 0.247826]  # m: link_ee at q0
  amplitudes: [0.02, 0.02, 0.01]
  points: 50
  orientation: [[-0.839907039442, 0.250243212517, -0.481595784539], [0.454988289860, -0.159093884414, -0.876170526800], [-0.295874671419, -0.955022235621, 0.019766342139]]
