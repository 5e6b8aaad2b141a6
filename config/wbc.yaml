# Whole-body controller (pmpc_wbc), read by loadWbcSettings() (wbc/include/pmpc_wbc/wbc_config.h).
# Thesis ch. 6.6.2, Table 6.1 (weighted) and ch. 5.4.3, Table 5.1 (strict hierarchy). Every key
# is required; unknown keys are errors.

# weighted: one QP (thesis ch. 6) | hierarchical: priorities 0 (EoM, contacts, torque limits,
# friction, CBF) > 1 (torso, swing) > 2 (contact forces), each in the null space of the above.
resolution: weighted

# Least-squares weights w of Table 6.1; the cost is sum w^2 |A x - b|^2 (w^2 weights the Hessian).
swing_weight: 100.0
torso_weight: 1.0
force_weight: 0.01

# Friction: inscribed pyramid with faces at mu / sqrt(2) (conservative w.r.t. the cone).
friction_coefficient: 0.7
min_normal_force: 0.0        # [N]
# |tau| limit [N m]; 0 takes each joint's URDF effort limit (80 N m on ANYmal C).
torque_limit: 0.0

# Joint-limit exponential CBF (6.37)-(6.38) on the URDF limits shrunk by the margin.
joint_limit_barrier: true
cbf_gamma1: 15.0             # [1/s]
cbf_gamma2: 15.0             # [1/s]
joint_limit_margin: 0.0      # [rad]

# Swing task qdd* = qdd_ff + kp (q* - q) + kd (qd* - qd), joint space.
swing_kp: 200.0              # [1/s^2]
swing_kd: 25.0               # [1/s]
# Stance PD torque around q* and the contact-consistent joint velocity.
stance_kp: 10.0              # [N m/rad]
stance_kd: 1.0               # [N m s/rad]
# Gain K of the swing integral term (6.39).
swing_integral_gain: 2.0     # [N m s/rad]

# Tikhonov term relative to the mean Hessian diagonal of each QP.
regularization: 1.0e-12
