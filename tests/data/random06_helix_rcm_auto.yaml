# A randomly generated arm (tests/data/random06_arm.urdf, from a helper's
# sweep of 20 random robots) without q0 (start: auto), a 2 cm helix through
# the trocar. Of the seven starts the search finds for the first point
# (none clear of the joint limits), the one with the highest m (restart 15,
# m 1.307) is followed by the search's own IK for only 12 more points, and
# every solver then converged 15 of the 40 (all 40 from the q0 of the file
# this one was made from). The search now ranks its starts by the points
# its IK follows from them: restart 14 follows all 39. Keys:
# docs/scenarios.md.
description: "random arm, helix through the trocar, no q0"
chain:
  urdf: random06_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.0480621409253, 0.238885507703, -0.241940181146]  # m, base_link
  shaft_from: interface_link
  shaft_to: w1_link
path:
  type: helix
  center: [0.0582146649875, 0.0461292921558, -0.3264646596]
  radius: 0.02
  points: 40
  orientation: [[-0.629849355571, -0.746904963149, 0.213126172277], [-0.536975159888, 0.220468703909, -0.814279576226], [0.561201805903, -0.627316926776, -0.539931483089]]
