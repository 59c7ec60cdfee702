# A pose/RCM conflict on a randomly generated 12-joint arm (tests/data/
# random12_arm.urdf, from a helper's sweep of 28 random robots: 8 revolute
# joints, a prismatic insertion before the shaft and a 3-joint wrist): the
# orientation asked turns the tip's z back against the shaft, beyond the
# wrist's bend, and following it pulls the shaft out until the trocar lies
# past w1_link, the shaft's end. There the RCM task's two rows leave one
# direction of p_trocar - p_end free to first order; hqp and hqp3 had ended
# 16 of 40 points with the RCM up to 21.7 mm off (the trocar crossing the
# end at every step), nsp 2 (up to 78 mm). The third row past the end
# (rcm_task.h) holds it. Keys: docs/scenarios.md.
description: "random 12-joint arm, pose/RCM conflict past the shaft's end"
chain:
  urdf: random12_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.1362022077323499, -0.7444175364352057, -0.9764785886285184]  # m, base_link
  shaft_from: interface_link
  shaft_to: w1_link
q0: [-0.7056344978597231, -0.14688782677325873, 0.12825011163380864, -0.28417234361791377,
     1.0768930006793105, -0.6184716479216017, 0.9200606831005553, 0.6157994561789364,
     0.03528139630217565, 0.3079908115771558, -0.02630799079779189, -0.1222188968782647]
path:
  type: helix
  center: [0.07489481616842575, -0.8151598407209668, -1.115834795550002]
  radius: 0.005456311444748806
  points: 40
  orientation:
  - [0.9392702978629662, 0.19945116120790984, 0.27926786754875854]
  - [-0.303226926900328, 0.8634077137869846, 0.40321278572946534]
  - [-0.16070077272682193, -0.4634073306130892, 0.8714521831856602]
