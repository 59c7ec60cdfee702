# KC-2's RCM helix with a trocar that moves 2 cm along each axis every 3
# points, and joint steps capped at 0.5 mrad (max_step): the RCM takes some
# 50 steps to catch up with the trocar, while the pose drifts, and then the
# pose as many more. The strict solvers had ended 13 of 20 points `stalled`
# after the RCM's correction (conflict_test.cc).
description: "KC-2, RCM helix, fast-moving trocar, 0.5 mrad step cap"
chain: {urdf: ../../data/urdf/kc2.urdf, base: base_link, tip: link_ee}
rcm:
  trocar: [0.406, -0.024, 0.415]
  shaft_from: interface_link
  shaft_to: pitch_link_1
  motion:
    amplitude: [0.02, 0.02, 0.02]
    period: 3
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0]
start: first_point
path:
  type: helix
  center: [0.476, -0.025, 0.264]
  radius: 0.035
  points: 100
  orientation: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]
solver:
  max_time_ms: 1.0e6   # the iterations decide, not the machine
  max_step: 0.0005
