# Perception pipeline (pmpc_perception, thesis section 6.3 and Appendix A).
# Read by pmpc_perception's loadPerceptionParams(); every key is required.

map:
  resolution: 0.04        # elevation map cell size [m]
  length: 8.0             # side of the robot-centred fused map [m]

fusion:                   # per-cell scalar Kalman filter (elevation-mapping style)
  noise_std: 0.01         # point height sigma at zero range [m]
  noise_per_meter: 0.005  # sigma growth with range [m/m]
  mahalanobis_limit: 3.0  # beyond: higher point replaces the cell, lower point is ignored
  process_noise_std: 0.0  # sigma added to every cell per update [m]

filter:                   # section 6.3.1, after inpainting
  median: structure_preserving  # plain (thesis 3x3) | structure_preserving: keeps 1-cell gaps, walls, corners

steppability:             # eq. (6.2), 3x3 neighbourhood
  max_normal_std: 0.02    # sigma_n [m]
  min_normal_z: 0.82      # 35 deg
  drop_height: 0.0        # window cells this far below the cell are left out (a drop-off beside it) [m]; 0 = full window
  min_window_cells: 4     # cells the window keeps after leaving out drop-offs

segmentation:             # eq. (6.3) and boundaries
  max_normal_std: 0.025   # sigma_n [m]
  min_normal_z: 0.87      # 30 deg
  min_cells: 4            # N
  max_step: 0.0           # height step that breaks connectivity (beyond the slope on both sides) [m]; 0 = plain labelling (thesis). 0.02: stones 164 -> 187/200 (segment stones) but ScenarioWalking.BoxUpAndDown falls
  margin: 0.04            # inward shrink where the region allows [m]
  contour_upsampling: 4   # contours traced on a k-times finer mask
  ransac:                 # for connected regions failing (6.3)
    distance_threshold: 0.025  # [m]
    max_iterations: 200
    probability: 0.99
    max_planes: 8
    hypothesis_points: 800     # hypotheses scored on an evenly strided subset of this size

sdf:                      # section 6.3.3
  vertical_margin: 0.02   # added to non-steppable cells before the SDF [m]
  box_margin: 0.25        # around the volume swept by the last plan [m]

torso:                    # section 6.3.4
  smoothing_std: 0.1      # Gaussian sigma [m]

convex_region:            # eq. (6.21)
  vertex_count: 16
  growth_factor: 1.05
  max_radius: 1.0         # [m]
  max_iterations: 4000
