# iiwa_insertion with the stack [[rcm], [axis], [pose]]: the pose's rows
# hold the axis's, and every point can meet all three (hqp converges on all
# 30). The pose level's share is cut while the axis is far off; nsp had
# stalled every point with the axis 0.6 rad off, because the guard's drift
# rule stopped at the pose level's stagnation (conflict_test.cc; a helper's
# sweep wrote this file). Keys: docs/scenarios.md.
description: "iiwa_insertion + RCM helix, [[rcm], [axis], [pose]]"
chain: {urdf: ../../data/urdf/iiwa_insertion.urdf, base: base_link, tip: link_ee}
rcm:
  trocar: [0.539829, 0.096396, 0.419532]
  shaft_from: interface_link
  shaft_to: roll_link
q0: [0.93, 0.4, -1.13, -1.23, 0.4, 1.6, 0.28, 0.07, 0.1, 0.1, 0.1, 0.1]
start: q0
path:
  type: helix
  center: [0.565044, 0.095336, 0.247826]
  radius: 0.01
  points: 30
  orientation:
    - [-0.839907039442, -0.5421957900247709, 0.024080913105149843]
    - [0.45498828986, -0.6792389920489944, 0.5758646088892689]
    - [-0.295874671419, 0.4946292722427686, 0.8171903461572939]
solver: {max_time_ms: 1000.0}  # iterations decide, not the machine's load
tasks:
  - [rcm]
  - [axis]
  - [pose]
