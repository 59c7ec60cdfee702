# The paper's unconstrained scenario (sec. IV-B) for KC-2: no RCM, Lissajous
# curve of eq. 23 with (A, B, C) = (0.04, 0.04, 0.02) m, N = 100,
# orientation R_up. Keys: docs/scenarios.md.
description: "KC-2, unconstrained Lissajous (paper sec. IV-B, eq. 23), R_up"
chain:
  urdf: ../urdf/kc2.urdf
  base: base_link
  tip: link_ee
# no rcm section: unconstrained
# rad, chain order joint_1..joint_7, joint_pitch_1..3, joint_yaw
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0, 0.0, 0.0]
path:
  type: lissajous
  center: [0.476, -0.025, 0.264]   # p0, m
  amplitudes: [0.04, 0.04, 0.02]   # (A, B, C), m
  points: 100                      # N
  orientation: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # R_up (rows)
solver:
  # Table I of the paper, written in rcmik's form (problems/settings.h,
  # docs/scenarios.md "Gain mapping"): the authors' manipulability row
  # A_3 = 0.01 dt grad(m)^T, b_3 = 0.025 m weighted by Table I's K_t3 = 0.001
  # becomes K_t3 = 0.001 * 0.01^2 = 1.0e-7 and K_r3 = 0.025 / 0.01 = 2.5.
  # Table I's K_r3 = 1e-3 does not appear in that row.
  # rcmik's defaults depart from that mapping in two gains, measured with
  # tools/run_main.sh (docs/scenarios.md "Tuned gains"): K_w1 = K_w2 = 1e4
  # (Table I's 1e-5 makes the joint-limit slack nearly free, so steps leave
  # the limits and stall when clamped) and K_t3 = 1e-6 (the authors' 1e-7
  # converges here but barely changes m).
  gains:
    K_t1: 1.0      # RCM task weight
    K_t2: 1.0      # pose task weight
    K_t3: 1.0e-6   # manipulability row weight (KC-2; authors' mapping: 1.0e-7)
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
