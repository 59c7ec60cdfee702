# Test and docs input (docs/manipulability.md, "Soft levels"): the paper's
# KC-1 RCM helix (data/scenarios/kc1_helix_rcm.yaml) with a task stack that
# puts a joint posture, pulled towards q0, below the pose. The posture is a
# soft task: it never blocks convergence. Default solver settings.
# Not in data/scenarios/, which `rcmik compare` runs in full.
description: "KC-1, RCM-constrained helix, R_down, posture towards q0 below the pose"
chain:
  urdf: ../../data/urdf/kc1.urdf
  base: base_link
  tip: link_ee
rcm:
  trocar: [0.406, -0.024, 0.415]  # m, base_link
  shaft_from: interface_link      # p_pre
  shaft_to: pitch_link            # p_post (first tool joint)
q0: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]
path:
  type: helix
  center: [0.468, -0.024, 0.279]  # p0, m
  radius: 0.035                   # A, m
  points: 100                     # N
  orientation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]  # R_down (rows)
tasks:
  - [rcm]
  - [pose]
  - - type: posture
      reference: [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]  # q0
      weight: 1.0
