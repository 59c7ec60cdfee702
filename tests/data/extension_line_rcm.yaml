# A 7-joint arm with pitch, yaw and a prismatic extension after the wrist
# (range [0, 0.04] m), the shaft interface_link -> pitch_link through the
# trocar; a 7-point line path. With the manipulability on, m rises as the
# extension goes to its lower bound 0: the optimum is on it. Ipopt's filter
# had allowed a 2.4 rad Newton step off the constraints there and never came
# back (0 of 30 points converged on a helper's 30-point path;
# IpoptOptions::theta_max_fact; nlp_solver_test).
description: "extension arm, RCM, line path to the extension's bound"
chain:
  urdf: extension_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.1807781409049891, -0.5653266051791915, 0.20886173690173573]
  shaft_from: interface_link
  shaft_to: pitch_link
q0: [1.013, -1.105, 1.101, 1.204, -0.176, -1.384, -1.822, 0.0, 0.0, 0.02]
path:
  type: csv
  file: extension_line.csv
solver:
  manipulability: true
