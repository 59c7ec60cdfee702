# A Lissajous path with an RCM on negaxis_arm.urdf, default settings, above a
# plane the tip must not cross. Near point 14 the path dips to 3 mm above the
# plane where the RCM and the pose cannot both be met: wqp's whole steps,
# pulled toward the pose, had crossed the plane by 24 mm (the linearised
# constraint holds to first order only; distance_constraint_test.cc), with
# the optimisation off.
description: "negaxis arm, RCM Lissajous above a plane, default settings"
chain:
  urdf: negaxis_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [-0.4487695542818223, 0.565828445284592, 0.1728204336439204]
  shaft_from: tool_base
  shaft_to: pitch_link
solver:
  manipulability: false
q0: [0.6109, 0.865, -1.2672, 0.9727, 0.7357, -0.423, -0.5837, -0.3991, -0.4211]
path:
  type: lissajous
  center: [-0.4370019409393512, 0.6781298232932347, 0.08629066005991658]
  amplitudes: [0.03, 0.03, 0.015]
  points: 25
  orientation:
  - [0.8965352036560257, 0.01260159601438569, 0.44279321176293873]
  - [-0.41642903556028726, -0.31684314208498443, 0.8521720962669707]
  - [0.15103472100075999, -0.9483942340037738, -0.27881336044138544]
constraints:
- type: distance
  frame: link_ee
  plane:
    point: [0, 0, 0.07129066005991658]
    normal: [0, 0, 1]
