# KC-2 with the RCM tracking a path read from a CSV file: the first 10 poses
# of the kc2_helix_rcm.yaml helix (eq. 22, N = 100, R_up), as
# x,y,z,qw,qx,qy,qz rows. An example of path.type csv; not a paper scenario.
description: "KC-2, RCM-constrained, first 10 helix poses read from a CSV file"
chain:
  urdf: ../urdf/kc2.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.406, -0.024, 0.415]  # m, base_link
  shaft_from: interface_link      # p_pre
  shaft_to: pitch_link_1          # p_post (first tool joint)
# rad, chain order joint_1..joint_7, joint_pitch_1..3, joint_yaw
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0]
path:
  type: csv
  file: ../paths/example_path.csv  # relative to this file
solver:
  # Table I of the paper, written in rcmik's form (problems/settings.h,
  # docs/scenarios.md "Gain mapping"): the authors' manipulability row
  # A_3 = 0.01 dt grad(m)^T, b_3 = 0.025 m weighted by Table I's K_t3 = 0.001
  # becomes K_t3 = 0.001 * 0.01^2 = 1.0e-7 and K_r3 = 0.025 / 0.01 = 2.5.
  # Table I's K_r3 = 1e-3 does not appear in that row.
  gains:
    K_t1: 1.0      # RCM task weight
    K_t2: 1.0      # pose task weight
    K_t3: 1.0e-7   # manipulability row weight (KC-2)
    K_r1: 1.0      # RCM residual gain
    K_r2: 1.0      # pose residual gain
    K_r3: 2.5      # manipulability target gain
    K_d1: 1.0e-5   # damping, level 1
    K_d2: 1.0e-9   # damping, level 2
    K_w1: 1.0e-5   # joint-limit slack weight, level 1
    K_w2: 1.0e-5   # joint-limit slack weight, level 2
  dt: 1.0              # s
  max_error: 1.0e-5    # pose error |log6| to converge
  rcm_error_max: 1.0e-5  # m
  max_iterations: 10000  # per path point
  max_time_ms: 10.0      # per path point
  manipulability: true   # optimise manipulability (the paper's "with optimization")
