# The paper's RCM-constrained scenario (sec. IV-A) for KC-2: Gen3 + 5-DOF
# hyper-redundant tool (11 joints), helix of eq. 22 with a 7 cm diameter,
# N = 100, orientation R_up (the paper's R_d). Keys: docs/scenarios.md.
description: "KC-2, RCM-constrained helix (paper sec. IV-A, eq. 22), R_up"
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
# At q0 the tip points near R_down (25 deg away); the first point asks R_up,
# 163 deg away. From q0 the differential solvers (hqp, wqp, nsp) stop in a
# local minimum against the joint_4 and yaw limits (pose error 0.17), so every
# solver starts from one common solve of the first point from q0
# (docs/scenarios.md "start").
start: first_point
path:
  type: helix
  center: [0.476, -0.025, 0.264]  # p0, m
  radius: 0.035                   # A, m (7 cm diameter)
  points: 100                     # N
  orientation: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # R_up (rows), the paper's R_d
solver:
  # Table I of the paper, written in rcmik's form (problems/settings.h,
  # docs/scenarios.md "Gain mapping"): the authors' manipulability row
  # A_3 = 0.01 dt grad(m)^T, b_3 = 0.025 m weighted by Table I's K_t3 = 0.001
  # becomes K_t3 = 0.001 * 0.01^2 = 1.0e-7 and K_r3 = 0.025 / 0.01 = 2.5.
  # Table I's K_r3 = 1e-3 does not appear in that row.
  # rcmik's defaults depart from that mapping in two gains, measured with
  # tools/run_main.sh (docs/scenarios.md "Tuned gains"): K_w1 = K_w2 = 1e4
  # (Table I's 1e-5 makes the joint-limit slack nearly free, so steps leave
  # the limits and stall when clamped) and K_t3 = 1e-9 (with the authors'
  # value the manipulability row's null-space motion never lets the pose
  # error settle below max_error).
  gains:
    K_t1: 1.0      # RCM task weight
    K_t2: 1.0      # pose task weight
    K_t3: 1.0e-9   # manipulability row weight (KC-2; authors' mapping: 1.0e-7)
    K_r1: 1.0      # RCM residual gain
    K_r2: 1.0      # pose residual gain
    K_r3: 2.5      # manipulability target gain
    K_d1: 1.0e-5   # damping, level 1
    K_d2: 1.0e-9   # damping, level 2
    K_w1: 1.0e4    # (Table I: 1e-5) joint-limit slack weight, level 1
    K_w2: 1.0e4    # (Table I: 1e-5) joint-limit slack weight, level 2
  dt: 1.0              # s
  max_error: 1.0e-5    # pose error |log6| to converge
  rcm_error_max: 1.0e-5  # m
  max_iterations: 10000  # per path point
  max_time_ms: 10.0      # per path point
  manipulability: true   # optimise manipulability (the paper's "with optimization")
