# A randomly generated 9-joint arm (tests/data/random09_arm.urdf, from a
# helper's hostile-input sweep: a continuous base joint, 4 revolute joints, a
# prismatic insertion and a 3-joint wrist), a 1.5 cm helix through the
# trocar from q0's tip pose. Every differential solver follows it with the
# optimisation off. With it on, the optimisation of point 5 moves the arm
# 1.2 rad along its self-motion and the next one puts j5 and the insertion
# on their lower limits; from there point 7 lies beyond the limits (a dead
# end: no seed near that q converges, the corner escape's neither), and
# hqp, hqp3 and nsp had converged 13 of 40 points. TrackPath's retry from
# an earlier point's q (retry_seeds) follows the whole path.
# Keys: docs/scenarios.md.
description: "random 9-joint arm with insertion, helix through the trocar (dead end of the optimisation)"
chain:
  urdf: random09_arm.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [-0.46142868174488394, 0.5165063973823795, 0.3810642931816707]  # m, base_link
  shaft_from: interface_link
  shaft_to: w1_link
# rad (m for j_ins), chain order j1..j5, j_ins, jw1..jw3
q0: [-0.7359088602103481, 0.32111377878147085, -0.3693076125356036, 0.2744194124529522,
     0.7939873312587047, 0.008122925474128281, 0.3430823492452846, 0.16395829930817274,
     0.19011086417476442]
path:
  type: helix
  center: [-0.5120495404768841, 0.6998559755503823, 0.4095464662949821]  # m
  radius: 0.015
  points: 40
  orientation:
  - [0.8754174236407458, 0.41178042220710964, -0.25314268362552317]
  - [0.01197879865203029, 0.5050638330501713, 0.8629988603280546]
  - [0.48321924917065456, -0.7585165841506708, 0.43720904473643396]
