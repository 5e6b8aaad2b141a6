#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/locomotion/locomotion_problem.h"

namespace pmpc::locomotion {

/// Settings of the open-loop planning loop (issue 7, `pmpc plan`).
struct PlanRolloutSettings {
  double duration = 8.0;            ///< planned (simulated) time [s]
  double tick = 1.0 / 400.0;        ///< rollout step of the feedback policy [s] (400 Hz loop)
  int ticksPerUpdate = 4;           ///< MPC every 4 ticks = 10 ms
  double footholdTolerance = 0.01;  ///< a stance foot counts as inside up to this [m]
  double kneeRadius = 0.08;         ///< knee collision sphere r_c [m] (DESIGN.md)
  double flatGroundHeight = 0.0;    ///< ground for the knee clearance without an SDF [m]
  /// Optional true terrain height h(x, y) (e.g. the simulator scene): stance feet are compared
  /// with it (PlanRolloutResult::worstStanceHeightError).
  std::function<double(double, double)> groundTruthHeight;
  /// Optional: called after every MPC update with its time, the state it planned from and its
  /// outcome (diagnostics, `pmpc plan --log`).
  std::function<void(double, const Eigen::VectorXd&, const ocs2::MpcUpdate&)> onUpdate;
};

/// What the planning loop measured.
struct PlanRolloutResult {
  Eigen::VectorXd initialState, finalState;  ///< 48
  std::vector<ocs2::MpcTiming> timings;      ///< one per MPC update
  int failedUpdates = 0;
  /// Max-abs defect of the planned trajectory: RK2 of node k vs node k+1, over all updates.
  double maxDynamicsViolation = 0.0;
  /// Same, over the updates after the first second (the cold start converged).
  double maxDynamicsViolationAfterOneSecond = 0.0;
  double lastCost = 0.0;
  double maxTheta = 0.0;                    ///< theta (6.36) reported by the solver
  long stanceChecks = 0, stanceInside = 0;  ///< stance feet vs their foothold half-spaces
  double worstFootholdViolation = 0.0;      ///< max over stance checks of -min(A p + b) [m]
  /// max over stance feet (with planned regions) of |z_foot - h_true(x, y)| [m]; 0 without
  /// groundTruthHeight. A foot over a gap shows as ~ the gap depth.
  double worstStanceHeightError = 0.0;
  /// min over ticks and knees of d_SDF(knee) - r_c (height above flat ground without an SDF).
  double minKneeClearance = std::numeric_limits<double>::infinity();
  double maxHorizontalDeviation = 0.0;  ///< max |p_xy(t) - p_xy(0)| [m]
};

/// Cost of one term of the loopshaped problem over a plan: the integral of its stage cost over
/// the nodes (h-weighted, as in the SQP merit) and, for a soft inequality, its smallest h.
struct TermCost {
  std::string name;  ///< term class (soft inequalities: the constraint's class)
  double cost = 0.0;
  double minValue = std::numeric_limits<double>::infinity();  ///< soft inequalities only
};

/// Per-term costs of `policy` (the MPC's current iterate: mpc.mpc().solver().policy()) against
/// the references of the last update: which term dominates an update.
std::vector<TermCost> policyCostBreakdown(const LocomotionMpc& mpc, const ocs2::Policy& policy);

/// Dummy-MRT loop: the MPC plans from the state its own policy predicts. Every tick the
/// loopshaped MPC model is integrated (RK2) under the feedback policy u = u* + K (x - x*); every
/// `ticksPerUpdate` ticks one MPC update (one SQP iteration) runs from that state.
PlanRolloutResult runPlanRollout(LocomotionMpc& mpc, const Eigen::VectorXd& initialState,
                                 const TwistCommand& command, const PlanRolloutSettings& settings);

}  // namespace pmpc::locomotion
