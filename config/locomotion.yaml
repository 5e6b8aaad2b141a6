# Locomotion MPC (pmpc_locomotion), read by loadLocomotionSettings()
# (include/perceptive_mpc/locomotion/locomotion_config.h). Thesis ch. 6.4-6.5, numbers from
# ../shared/DESIGN.md. Every key is required; unknown keys are errors.

# configuration_dependent: (6.8) with M_B(q_j); single_rigid_body: inertia frozen at the nominal
# stance (section 6.7.2.2 comparison).
torso_model: configuration_dependent
horizon: 1.0                 # [s]
dt: 0.015                    # [s] node spacing (about 67 nodes)
threads: 2                   # LQ approximation workers
terminal_lqr: true           # (6.24); falls back to the stage weight if the LQR has no solution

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
  enabled: true              # (6.23), rows only when the terrain snapshot has an SDF
  knee_radius: 0.08          # [m]
  foot_radius: 0.0           # [m] point feet
  mid_swing_margin: 0.04     # [m]
  mu: 2.5
  delta: 0.005

swing_kp: 3.0                # [1/s] normal-direction swing velocity tracking (6.25 ff.)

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
