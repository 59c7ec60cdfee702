# A Lissajous path with an RCM on a 9-joint arm of oblique axes
# (oblique_arm.urdf), default settings. Points 2, 3, 12, 13, 21 and 22 meet
# the pose or the RCM but not both with any solver: there ipopt ended at the
# pose with the shaft 4-15 cm off the trocar (unclocked), where its seed had
# kept it (nlp_solver_test.cc).
description: "oblique arm, RCM Lissajous, default settings"
chain:
  urdf: oblique_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [-0.189205, -0.126135, 0.710433]
  shaft_from: interface_link
  shaft_to: pitch_link
q0: [0.2, 0.5, -0.3, 1.0, 0.4, -0.6, 0.3, 0.1, -0.1]
path:
  type: lissajous
  center: [-0.236471, -0.180862, 0.866313]
  points: 40
  orientation:
  - [-0.140490424748, -0.986418411722, -0.085094991449]
  - [0.982432011834, -0.128225477385, -0.135593396128]
  - [0.122840476547, -0.102649617461, 0.987103476519]
  amplitudes: [0.02, 0.02, 0.01]
