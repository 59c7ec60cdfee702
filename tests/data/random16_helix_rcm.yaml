# A randomly generated 7-joint arm with a prismatic insertion and a 4-joint
# wrist (tests/data/random16_arm.urdf, from a helper's sweep of 20 random
# robots), a 2 cm helix through the trocar. Every solver follows it with the
# optimisation off. With it on, the optimisation of the first points drives
# j5 and the insertion to their upper limits, and from there the correction
# of later points stalls with j4 at its limit too (a local minimum of the
# errors that the limits hold): hqp had converged 23 of 40 points, nsp 34.
# Keys: docs/scenarios.md.
description: "random 7-joint arm with insertion, helix through the trocar"
chain:
  urdf: random16_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [-0.673696882594, -0.292218219464, 0.863306007314]  # m, base_link
  shaft_from: interface_link
  shaft_to: w1_link
q0: [0.104, 0.5882, 0.5049, 0.1314, 0.935, 0.9552, 0.5388, 0.001, -0.1253, -0.0696, -0.1837, 0.2319]
path:
  type: helix
  center: [-0.855422347746, -0.134152021689, 0.797453388738]
  radius: 0.02
  points: 40
  orientation: [[-0.144730608959, 0.821003596068, -0.552273615226], [0.279100253488, 0.569359405746, 0.773261220799], [0.94929242035, -0.0422251386339, -0.311546045287]]
