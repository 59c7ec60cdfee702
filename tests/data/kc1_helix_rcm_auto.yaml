# Test input (tests/solvers/start_configuration_test.cc): the paper's KC-1
# RCM helix (data/scenarios/kc1_helix_rcm.yaml) without q0, so rcmik finds the
# start itself (start: auto, the default without q0; docs/scenarios.md).
# Not in data/scenarios/, which `rcmik compare` runs in full.
description: "KC-1, RCM-constrained helix, R_down, no q0 (start: auto)"
chain:
  urdf: ../../data/urdf/kc1.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.406, -0.024, 0.415]  # m, base_link
  shaft_from: interface_link      # p_pre
  shaft_to: pitch_link            # p_post (first tool joint)
path:
  type: helix
  center: [0.468, -0.024, 0.279]  # p0, m
  radius: 0.035                   # A, m (7 cm diameter)
  points: 100                     # N
  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]  # R_down (rows)
solver:
  # Table I of the paper, written in rcmik's form (rcmik/problems/settings.h,
  # docs/scenarios.md "Gain mapping"): the authors' manipulability row
  # A_3 = 0.01 dt grad(m)^T, b_3 = 0.025 m weighted by Table I's K_t3 = 0.01
  # becomes K_t3 = 0.01 * 0.01^2 = 1.0e-6 and K_r3 = 0.025 / 0.01 = 2.5.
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
    K_t3: 1.0e-9   # manipulability row weight (KC-1; authors' mapping: 1.0e-6)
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
