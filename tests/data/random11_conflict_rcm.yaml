# A pose/RCM conflict on a randomly generated 7-joint arm at 3x scale with a
# 3-joint wrist (tests/data/random11_arm.urdf, from a helper's sweep of 20
# random robots): the helix asks the tip 2.9 rad from the shaft, beyond what
# the wrist bends. The tip could follow it only with the shaft pulled out
# until its line alone passes the trocar (the trocar 0.8-0.9 shaft lengths
# past w1_link): that had been reported `converged` by hqp, ipopt and
# hqp_restart at every point. Keys: docs/scenarios.md.
description: "random 7-joint arm, pose/RCM conflict (trocar would leave the shaft)"
chain:
  urdf: random11_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [-1.42637707821, 0.833973817496, 0.197527834067]  # m, base_link; 40 % along the shaft at q0
  shaft_from: interface_link
  shaft_to: w1_link
q0: [0.1688, -1.146, 0.5522, 0.967, 0.0148, -0.6636, -0.0201, 0.055, 0.2719, -0.1557]
path:
  type: helix
  center: [-1.19232095033, 0.51511628256, 0.674403673848]
  radius: 0.06
  points: 30
  orientation: [[-0.884884788376, -0.109395031891, -0.452782109075], [-0.334128343551, 0.826337612555, 0.453347990084], [0.324556869187, 0.552448076361, -0.767765564211]]
