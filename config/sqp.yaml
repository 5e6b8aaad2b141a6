# Settings of the multiple-shooting SQP / MPC of ocs2_core (read by src/tools/sqp_config.h,
# loadSqpConfig()); every key is required. Thesis values (ch. 6.5, Algorithm 4) as defaults.

# MPC horizon [s] and nominal node spacing [s] (a node is also placed at every event).
horizon: 1.0
dt: 0.015
# Discretization of (6.26): euler, rk2 (thesis) or rk4.
integrator: rk2
# SQP iterations per MPC update (1 = real-time iteration).
max_iterations: 1
# Step norm ||dw||_2 and relative cost change below which the SQP reports convergence.
step_tolerance: 1.0e-8
cost_tolerance: 1.0e-12
# KKT stopping: primal residual (max-abs defect, equality and hard-inequality violation) and dual
# residual (max-abs gradient of the projected QP Lagrangian at the iterate) both below these.
primal_tolerance: 1.0e-9
dual_tolerance: 1.0e-9
# Threads of the LQ approximation (results are bit-identical for any count).
threads: 1

# Filter line search, Algorithm 4.
line_search:
  alpha_min: 1.0e-4
  theta_max: 1.0e-2
  theta_min: 1.0e-6
  eta: 1.0e-4
  gamma_phi: 1.0e-6
  gamma_theta: 1.0e-6
  gamma_alpha: 0.5
  # theta: "thesis" = (6.36) dt ||[F; G]||_2 or "ocs2" = sqrt(sum_k dt_k ||[F_k; G_k]||^2).
  theta_metric: ocs2

# Interior point for hard stage-wise inequalities.
interior_point:
  max_iterations: 50
  tolerance: 1.0e-9
  mu_tolerance: 1.0e-12
