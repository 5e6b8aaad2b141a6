# Locomotion MPC (pmpc_locomotion), read by loadLocomotionSettings()
# (include/perceptive_mpc/locomotion/locomotion_config.h). Thesis ch. 6.4-6.5, numbers from
# ../shared/DESIGN.md. Every key is required; unknown keys are errors.

# configuration_dependent: (6.8) with M_B(q_j); single_rigid_body: inertia frozen at the nominal
# stance (section 6.7.2.2 comparison).
torso_model: configuration_dependent
horizon: 1.0                 # [s]
dt: 0.015                    # [s] node spacing (about 67 nodes)
threads: 2                   # LQ approximation workers
# Terminal weight (6.24). true: S_LQR of the projected stance model on its controllable
# subspace (the stance feet are fixed by the equalities yet tracked, so the full LQR has no
# solution; include/perceptive_mpc/locomotion/terminal_lqr.h). false: the projected stage
# Hessian. false by default: with the LQR, trot in place sways 2.1 cm instead of 1.96 cm
# (issue 7 asks < 2 cm) and standing ends at 0.03 instead of < 0.02 (m/s, rad/s) at T.
terminal_lqr: false
# A stamped terrain snapshot older than this falls back to the flat plane at the feet (counted).
terrain_max_age: 1.0         # [s]

# Relaxed barriers (6.18): mu / delta per constraint family.
friction:
  coefficient: 0.7           # mu_c of (6.22)
  mu: 0.1
  delta: 5.0
foothold: {mu: 0.1, delta: 0.005}
joint_limits: {mu: 0.1, delta: 0.01}
torque_limits:
  enabled: true              # tau = J' lambda per leg, (6.20)
  limit_scale: 1.0           # of the URDF effort limits
  mu: 1.0
  delta: 1.0
collision:
  # (6.23), rows only when the terrain snapshot has an SDF: knee spheres always, FOOT frames in
  # swing. Session 2 turned it off because the closed-loop trot on a terrain model fell with it
  # (3.7 s at mu 2.5); that fall was the gait-schedule bug fixed in 2dd56f8 (the trot fell
  # without the term too). With the fix, DESIGN.md's mu/delta walk (test_locomotion_controller_walk
  # StartsWalkingOnATerrainModel, pmpc scenario flat --perfect-terrain / --distance 2).
  enabled: true
  knee_radius: 0.08          # [m]
  foot_radius: 0.0           # [m] point feet
  # [m] required of a swing foot at mid-swing; capped at half the swing reference's own
  # clearance near lift-off and touch-down (collision_constraint.cpp)
  mid_swing_margin: 0.04
  swing_feet: true           # foot rows while in swing (knees always)
  mu: 2.5
  delta: 0.005

# SQP real-time iteration (ocs2_core). theta_metric: constraint violation of the filter line
# search, "thesis" = (6.36) dt ||[F; G]||_2, "ocs2" = sqrt(sum_k dt_k ||[F_k; G_k]||^2) (OCS2's,
# 8.2x larger at dt = 15 ms). warm_start_initializer: mode-aware warm start of the nodes whose
# contact mode changed or that entered the horizon (locomotion_initializer.h).
real_time_iteration:
  theta_metric: ocs2
  warm_start_initializer: false

swing_kp: 3.0                # [1/s] normal-direction swing velocity tracking (6.25 ff.)

# Diagonal tracking weights W_B, W_i of (6.16), [x, y, z] (or per-joint HAA, HFE, KFE) each;
# the leg weights are shared by all four legs.
tracking_weights:
  orientation: [100, 300, 300]         # log-map error, world axes
  position: [1000, 1000, 1500]
  angular_velocity: [5, 5, 5]          # base frame
  linear_velocity: [15, 15, 30]        # base frame
  joint_position: [2, 2, 1]
  joint_velocity: [0.02, 0.02, 0.01]
  foot_position: [60, 60, 60]
  foot_velocity: [4, 4, 4]
  contact_force: [0.001, 0.001, 0.001]

# References (6.4.5).
references:
  nominal_height: 0.575      # [m] above the torso layer
  swing_height: 0.10         # [m] apex above the highest terrain between footholds
  liftoff_speed: 0.2         # [m/s]
  touchdown_speed: 0.4       # [m/s] downwards
  sample_interval: 0.02      # [s]
  max_acceleration: 1.0      # [m/s^2] command rate limit
  kinematic_weight: 1.0      # w_kin of (6.13)
  max_leg_extension: 0.62    # [m]
  velocity_feedback_gain: 1.0  # scales sqrt(h/g) in (6.12)
  # FOOT frame above the contact surface at contact [m]: ANYmal C URDF foot sphere r 0.03 m
  # centred 0.0225 m above the frame. Foothold / swing targets from the terrain are lifted by it.
  foot_contact_offset: 0.0075
  # Hysteresis of the foothold choice [m^2, the unit of (6.13)]: a stance already placed keeps
  # its region unless another scores better by this much (0: off). 0.02 (session 4, stones,
  # course held): perception seed 0 1.57 -> 3.15 m, seed 2 fell at 2.46 m -> 5.76 m, no fall,
  # 2 missteps; but perfect-terrain seed 7 fell at 0.82 m (was a pass) and
  # SteppingStonesSeed2PerfectTerrain got a misstep: left off.
  foothold_switch_cost: 0.0
