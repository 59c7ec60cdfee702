# A position-only stack on a 3-joint arm (three_joint_arm.urdf), no q0
# (start: auto): the start search solved the full pose, which the arm cannot
# reach with the identity orientation, and the run failed with "no start
# configuration found ... pose error 0.056" (start_configuration_test.cc).
description: "3-joint arm, position-only helix, start: auto"
chain: {urdf: three_joint_arm.urdf, base: base, tip: tip}
tasks: [[position]]
path:
  type: helix
  center: [0.2, 0.0, 1.0]
  radius: 0.02
  points: 10
  orientation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
