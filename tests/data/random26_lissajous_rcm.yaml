# A randomly generated 9-joint arm (tests/data/random26_arm.urdf, from a
# helper's sweep of 32 random robots), a Lissajous path through the trocar.
# With the optimisation off every differential solver follows all 40
# points; with it on, the correction stalled at 12 points (13-19, 25-27,
# 38, 39; at point 25 with joints 2 and 5 held at their limits): 28 of 40
# converged, also with the held joints moved a tenth of their ranges
# inside; a quarter converges all 40 (docs/manipulability.md, "Corners of
# the joint limits"). Keys: docs/scenarios.md.
description: "random 9-joint arm, Lissajous through the trocar"
chain:
  urdf: random26_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.475532873199, 0.834625282748, 1.58848709063]  # m, base_link
  shaft_from: interface_link
  shaft_to: w1_link
q0: [-0.1712, -0.436, 0.4966, -0.0624, 0.0101, -0.3585, -0.1079, -0.1931, 0.1683]
path:
  type: lissajous
  center: [0.581160074052, 0.999099081745, 1.76335967704]
  amplitudes: [0.045, 0.045, 0.02]
  points: 40
  orientation: [[0.184657525865, -0.822247606627, 0.538340479193], [0.726800241126, 0.482966615705, 0.488369386441], [-0.661561038484, 0.301084907477, 0.686793179093]]
