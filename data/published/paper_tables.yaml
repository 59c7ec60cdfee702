# The paper's published results, NOT measured by rcmik: Colan, Davila and
# Hasegawa, "Manipulability maximization in constrained inverse kinematics of
# surgical robots", Table II (RCM-constrained helix, eq. 22) and Table III
# (unconstrained Lissajous path, eq. 23), the percentages of sec. IV-A/B
# ("incremented in 21% ... about 11%", "6% ... about 146%") and the timing of
# sec. IV-C. Transcribed from the project's copy of the paper's tables
# (chains.md, "The paper's reported results"). `rcmik compare` reads this file
# and prints these values beside its own, labelled "published (paper), not
# measured here". Keys under `scenarios` are rcmik scenario names
# (data/scenarios/<name>.yaml); `off` / `on` = without / with manipulability
# optimisation; avg_rcm_error_mm is in millimetres, pose errors are |log6|.
# `orientation_note` (optional, rcmik's, not the paper's) says why a scenario
# file's target orientation departs from the stated R_d; compare prints it
# after the departure it measures from the file. `start_note` (optional,
# rcmik's) says why a scenario file starts from a common solve of its first
# point (`start: first_point`) instead of the paper's q0.
source: "Colan, Davila and Hasegawa, Manipulability maximization in constrained inverse kinematics of surgical robots, Tables II and III"
orientation: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # R_d as the paper states it for all four runs (R_up)
# The names the paper's setup uses for the two orientations (docs/scenarios.md,
# `path.orientation`); compare names a scenario's orientation by these.
orientation_names:
  R_up: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]
  R_down: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
timing: "mean solve time per path point under 1 ms with the RCM and under 0.3 ms without (C++, Pinocchio 2.6.10, CasADi 3.5.5 + OSQP 0.5.0, Intel i9-11900); manipulability optimisation added about 10 %"
# Table I of the paper in rcmik's task-row form, per chain (docs/scenarios.md
# "Gain mapping": K_t3 = Table I's K_t3 * 0.01^2, K_r3 = 0.025 / 0.01; the
# other gains as Table I lists them). compare reports where a scenario file
# departs from these.
table_I_gains:
  KC-1: {K_t1: 1.0, K_t2: 1.0, K_t3: 1.0e-6, K_r1: 1.0, K_r2: 1.0, K_r3: 2.5, K_d1: 1.0e-5, K_d2: 1.0e-9, K_w1: 1.0e-5, K_w2: 1.0e-5}
  KC-2: {K_t1: 1.0, K_t2: 1.0, K_t3: 1.0e-7, K_r1: 1.0, K_r2: 1.0, K_r3: 2.5, K_d1: 1.0e-5, K_d2: 1.0e-9, K_w1: 1.0e-5, K_w2: 1.0e-5}
scenarios:
  kc1_helix_rcm:
    table: II
    chain: KC-1
    off: {avg_manipulability: 0.270, max_manipulability: 0.381, avg_rcm_error_mm: 0.0056, avg_pose_error: 6.6e-6}
    on: {avg_manipulability: 0.329, max_manipulability: 0.386, avg_rcm_error_mm: 0.0061, avg_pose_error: 11.0e-6}
    avg_manipulability_change_percent: 21
    orientation_note: "with the RCM, KC-1's two-joint +-90 deg wrist cannot tilt the jaw as far from the shaft as R_up needs; the authors' own setup paired R_down with KC-1 (docs/chains.md, docs/scenarios.md)"
  kc2_helix_rcm:
    table: II
    chain: KC-2
    off: {avg_manipulability: 0.437, max_manipulability: 0.472, avg_rcm_error_mm: 0.0049, avg_pose_error: 0.7e-6}
    on: {avg_manipulability: 0.483, max_manipulability: 0.512, avg_rcm_error_mm: 0.0070, avg_pose_error: 0.6e-6}
    avg_manipulability_change_percent: 11
    start_note: "from q0 the differential solvers stop in a local minimum at the joint_4 and yaw limits (docs/scenarios.md, \"Start of kc2_helix_rcm\")"
  kc1_lissajous:
    table: III
    chain: KC-1
    off: {avg_manipulability: 0.383, max_manipulability: 0.416, avg_pose_error: 1.1e-6}
    on: {avg_manipulability: 0.406, max_manipulability: 0.444, avg_pose_error: 1.5e-6}
    avg_manipulability_change_percent: 6
    orientation_note: "with R_down, the orientation the authors pair with KC-1, hqp without optimisation reproduces Table III's KC-1 column, with R_up it does not (docs/scenarios.md, \"Orientation of kc1_lissajous\")"
  kc2_lissajous:
    table: III
    chain: KC-2
    off: {avg_manipulability: 0.334, max_manipulability: 0.376, avg_pose_error: 0.4e-6}
    on: {avg_manipulability: 0.824, max_manipulability: 0.910, avg_pose_error: 1.9e-6}
    avg_manipulability_change_percent: 146
