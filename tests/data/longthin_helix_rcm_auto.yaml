# start: auto on a 7-joint arm with a long thin tool (longthin_arm.urdf),
# default settings. The converged start of highest m among the first four
# has joint_5 and joint_7 within 0.4 % of their ranges of a limit; from it
# every solver stalled 19 of 20 helix points (start_configuration_test.cc).
description: "long thin tool, RCM helix, start: auto"
chain:
  urdf: longthin_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [-0.620853416179185, -0.327594061706529, 0.260079125245557]
  shaft_from: interface_link
  shaft_to: pitch_link
path:
  type: helix
  center: [-0.820549453861225, -0.144920918687533, 0.0934211190000842]
  radius: 0.035
  points: 20
  orientation: [[-0.268766147450665, -0.554879251825329, -0.787320629653694], [-0.947120074959253, 0.301002988552775, 0.111178975042397], [0.175294955984782, 0.775568318574232, -0.606436692186606]]
