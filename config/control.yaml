# Locomotion runtime (pmpc_control), read by loadLocomotionControllerSettings()
# (include/perceptive_mpc/control/locomotion_controller.h). Thesis ch. 6.6; the MPC and the WBC
# read config/locomotion.yaml and config/wbc.yaml. Every key is required; unknown keys are errors.

initial_gait: stance         # gait until setGait (stance|trot|pace|dynamic_walk|...)
mpc_period: 0.01             # [s] MPC update period in lockstep (100 Hz, DESIGN.md); real time:
                             # an update that takes longer counts as a deadline miss
control_period: 0.0025       # [s] 400 Hz tick
max_policy_age: 0.1          # [s] older policy (or past its horizon) -> stance hold

contact_events:              # 6.6.1
  early_contact_window: 0.1  # [s] measured contact with a planned touchdown this close = early
  regain_velocity: 0.4       # [m/s] downward foot speed of the regaining motion
  report_early_contacts: true  # early contacts become the MPC's initial contact state
  early_contact_stance: true   # the WBC holds an early-contact foot (zero force) instead of
                               # tracking the rest of its swing into the ground

stance_hold:                 # fallback without a valid policy: torso PD towards the held pose
  kp: 100.0                  # [1/s^2]
  kd: 20.0                   # [1/s]

# ground_truth: the measured base state as is (simulator) | kinematic_estimator: base position and
# linear velocity from the legs + IMU Kalman filter (orientation, angular rate still measured).
state_source: ground_truth
estimator:
  accelerometer_noise: 0.5        # [m/s^2]
  position_process_noise: 0.01    # [m/s]
  stance_foot_noise: 0.002        # [m/s]
  swing_foot_noise: 10.0          # [m/s]
  foot_position_noise: 0.005      # [m]
  foot_velocity_noise: 0.05       # [m/s]
  swing_measurement_scale: 1000.0 # [-]
  contact_settle_time: 0.01       # [s] a contact is a stance foot only after this long (the foot
                                  # still slides at touchdown: ~0.3 m/s velocity jumps without it)
  velocity_gate: 16.27            # [-] chi-square (3 dof, 99.9 %) gate on a stance foot's velocity
                                  # innovation (slipping foot); 0: off

# Generalized-momentum observer: the base wrench it sees beyond the foot forces goes into the
# WBC reference as the disturbance estimate of (6.6).
disturbance_estimate: false
observer_gain: 20.0               # [1/s]
observer_contact_threshold: 30.0  # [N]
