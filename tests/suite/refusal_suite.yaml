# A suite where one solver refuses the robot (tests/suite/suite_test.cc):
# nlopt takes no stack with more equality rows than joints, and RCM + pose
# are 8 rows on this 6-joint chain. The suite lists the refusal and goes on.
description: "refusal: a 6-joint chain that nlopt cannot take with the RCM"
seed: 7
cases: 1
points: 3
families: [rcm_helix]
solvers: [hqp, nlopt]
solver:
  max_iterations: 200
  max_time_ms: 100000.0
robots:
  - name: scara6
    urdf: scara6.urdf
    base: base_link
    tip: tool_tip
    shaft_from: interface_link
    shaft_to: pitch_link
    start: [0.3, 0.8, -0.15, 0.2, 0.1, -0.1]
