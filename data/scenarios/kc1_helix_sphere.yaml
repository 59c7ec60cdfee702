# A spherical obstacle beside KC-1's tool shaft (issue 12): kc1_helix_rcm
# (same chain, trocar, q0 and path) with a distance constraint that keeps
# the shaft, the segment [interface_link, pitch_link], at least 3 mm from a
# sphere of radius 1 cm centred at [0.482, -0.024, 0.36] m, below the trocar
# on the +x side of the cone the shaft sweeps. Measured with hqp on
# kc1_helix_rcm (geometry.csv, rcmik at 1188c71): without the constraint the
# shaft passes within 3 mm of the sphere at points 50, 51, 74-76, 98 and 99
# (down to 4.4 mm inside it, near the pitch_link end), 7 of 100 points, and
# >= 3 mm everywhere else (point 0 included). KC-1's pose and RCM fix the
# shaft line (its redundancy moves the arm behind the interface), so at
# those points the constraint must win over the pose: they cannot converge.
# Tests a segment/sphere distance at every level. Keys: docs/scenarios.md.
description: "KC-1, RCM helix with a spherical obstacle beside the tool shaft (3 mm clearance)"
chain:
  urdf: ../urdf/kc1.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.406, -0.024, 0.415]  # m, base_link
  shaft_from: interface_link      # p_pre
  shaft_to: pitch_link            # p_post (first tool joint)
# rad, chain order joint_1..joint_7, joint_pitch, joint_yaw
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]
path:
  type: helix
  center: [0.468, -0.024, 0.279]  # p0, m
  radius: 0.035                   # A, m (7 cm diameter)
  points: 100                     # N
  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]  # R_down (rows)
solver:
  # No gains: rcmik's defaults (rcmik/problems/settings.h; docs/scenarios.md "Gain
  # mapping"). The budgets below are the authors' benchmark settings.
  dt: 1.0              # s
  max_error: 1.0e-5    # pose error |log6| to converge
  rcm_error_max: 1.0e-5  # m
  max_iterations: 10000  # per path point
  max_time_ms: 10.0      # per path point
  manipulability: true   # optimise manipulability (the paper's "with optimization")
constraints:
  # The shaft keeps 3 mm from a 1 cm sphere below the trocar (base_link).
  - type: distance
    segment: [interface_link, pitch_link]
    sphere: {center: [0.482, -0.024, 0.36], radius: 0.01}
    min: 0.003
