#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"
#include "pmpc_wbc/wbc_reference.h"
#include "pmpc_wbc/wbc_settings.h"

namespace pmpc::wbc {

/// Decision variables of the whole-body QP: x = [qdd (18); lambda (12)], the generalized
/// accelerations and the world-frame forces of all four feet. The joint torques are eliminated
/// through the bottom 12 rows of the equations of motion (6.6),
///     tau = M_j qdd + h_j - tau_dist_j - J_j^T lambda  =  T x + t0,
/// so the QP stays at 30 variables. Swing-foot forces are fixed to zero by equality rows, which
/// keeps every matrix the same size for any contact configuration (no reallocation ever).
constexpr int kNumVariables = 30;
constexpr int kNumEqualities = 18;  ///< 6 floating-base rows of (6.6) + 3 per foot
constexpr int kNumTorqueLimitRows = 24;
constexpr int kFrictionRowsPerFoot = 5;  ///< four pyramid faces + minimum normal force
constexpr int kNumBarrierRows = 24;
constexpr int kMaxInequalities = kNumTorqueLimitRows + 4 * kFrictionRowsPerFoot + kNumBarrierRows;

using VariablesMatrix = Eigen::Matrix<double, Eigen::Dynamic, kNumVariables>;

/// The tasks of Table 6.1 / Table 5.1 at one state, as affine functions of x:
///   (=)  floating-base equations of motion (with tau_dist), no motion of stance feet
///        (J_i qdd + Jdot_i v = 0), zero force on swing feet:            E x = e
///   (>=) torque limits, friction pyramid, joint-limit exponential CBF:  D x >= f
///   (ls) torso acceleration, swing-leg joint acceleration, contact force: A_k x ~ b_k
///
/// Friction: the cone |lambda_t| <= mu lambda_n is replaced by the inscribed pyramid
/// |lambda . t_1|, |lambda . t_2| <= (mu / sqrt 2) lambda . n (t_1, t_2, n orthonormal, n the
/// terrain normal), plus lambda . n >= minNormalForce; it is conservative: pyramid => cone.
/// Joint limits: eqs. (6.37)-(6.38) on the URDF limits (shrunk by the margin).
/// Swing legs are tracked in joint space (the MPC plans joint velocities):
///     qdd_j = qdd_ff + kp (q* - q) + kd (qd* - qd).
struct WbcTasks {
  Eigen::Matrix<double, kNumEqualities, kNumVariables> equality;
  Eigen::Matrix<double, kNumEqualities, 1> equalityRhs;
  Eigen::Matrix<double, kMaxInequalities, kNumVariables> inequality;
  Eigen::Matrix<double, kMaxInequalities, 1> inequalityRhs;
  int numInequalities = 0;
  Eigen::Matrix<double, 12, kNumVariables> torqueMap;  ///< T
  Vector12d torqueOffset;                              ///< t0
  Eigen::Matrix<double, 6, kNumVariables> torso;
  Vector6d torsoTarget;
  /// Swing rows (3 per swing leg) and force rows (3 per stance foot), first numXRows used.
  Eigen::Matrix<double, 12, kNumVariables> swing;
  Vector12d swingTarget;
  int numSwingRows = 0;
  Eigen::Matrix<double, 12, kNumVariables> force;
  Vector12d forceTarget;
  int numForceRows = 0;
  /// x the regularisation pulls free directions towards: zero accelerations, reference forces.
  Eigen::Matrix<double, kNumVariables, 1> restingPoint;
};

/// Constant part: the model, foot frames, limits (Pinocchio-style Model of the WBC).
struct WbcModel {
  WbcModel(const model::Model& robot, const std::vector<std::string>& footFrames,
           const WbcSettings& settings);
  const model::Model& robot;
  WbcSettings settings;
  std::array<int, 4> footFrames{};
  Vector12d lowerLimits, upperLimits, torqueLimits;
};

/// Scratch of the task assembly (allocated once).
struct WbcTaskData {
  explicit WbcTaskData(const WbcModel& model);
  model::Data robot;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;  ///< 6 x 18
  std::array<Eigen::Matrix<double, 3, 18>, 4> footJacobians;
  std::array<Eigen::Vector3d, 4> footBiasAccelerations;  ///< Jdot v
  Eigen::VectorXd q, v;
  WbcTasks tasks;
};

/// Fills data.tasks (and the foot Jacobians) at state (q, v). No allocation.
void buildWbcTasks(const WbcModel& model, WbcTaskData& data, const Vector18d& q, const Vector18d& v,
                   const WbcReference& reference);

}  // namespace pmpc::wbc
