# One target on desk20_arm.urdf, stack rcm > position > axis, a sphere at the
# tip and a plane on the wrist segment [pitch_link, link_ee], from a seed
# clear of both. The position and the axis cannot both be met there: the
# point stalls with joints on their limits, and the hold steps of the levels
# above the lowest had ended it 0.19 mm across the plane (a helper's sweep;
# distance_constraint_test.cc).
description: "desk20 arm, a wrist-segment plane, three levels, one stalled point"
chain:
  urdf: desk20_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.11584513011837194, 0.1061871718724095, 0.04015313887488358]
  shaft_from: tool_base
  shaft_to: pitch_link
q0: [1.4148543615730202, -1.1717908718138432, -0.68951484535177843, -1.1051194774910151,
     -0.88890466664019896, -0.86444275960866679, -1.8271261456310481, 0.69032137219923229,
     -0.18153267643424542]
path:
  type: csv
  file: desk20_segment_target.csv
solver:
  manipulability: false
tasks:
- [rcm]
- [position]
- - type: axis
    axis: [0, 0, 1]
constraints:
- type: distance
  frame: link_ee
  sphere:
    center: [0.12811043990828713, 0.10172851380088035, 0.014003451390257417]
    radius: 0.0018
- type: distance
  segment: [pitch_link, link_ee]
  plane:
    point: [0.13111043990828714, 0, 0]
    normal: [1, 0, 0]
