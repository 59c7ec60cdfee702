# kc2_helix_rcm's path and trocar with the stack [[rcm], [position], [pose]]
# and the target orientation R_up turned 120 deg about the tip's y axis:
# reachable only from some points of the path, so the pose level conflicts
# below the position (docs/manipulability.md, "Levels below level 2";
# StrictSolvers.AConflictBelowNeverDragsTheLevelsAboveIt runs the same).
# 30 points, tracked from q0. Keys: docs/scenarios.md.
description: "KC-2 + RCM helix, [[rcm], [position], [pose]], target turned 120 deg"
chain: {urdf: ../../data/urdf/kc2.urdf, base: base_link, tip: link_ee}
rcm:
  trocar: [0.406, -0.024, 0.415]
  shaft_from: interface_link
  shaft_to: pitch_link_1
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0]
start: q0
path:
  type: helix
  center: [0.476, -0.025, 0.264]
  radius: 0.035
  points: 30
  # R_up (rows) times a 120 deg rotation about y.
  orientation:
    - [-0.5, 0.0, 0.8660254037844387]
    - [-0.8660254037844387, 0.0, -0.5]
    - [0.0, -1.0, 0.0]
solver: {max_time_ms: 1000.0}  # iterations decide, not the machine's load
tasks:
  - [rcm]
  - [position]
  - [pose]
