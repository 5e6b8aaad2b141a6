#pragma once

#include <string>

namespace pmpc::wbc {

/// How the tasks of the whole-body QP are traded off.
enum class WbcResolution {
  kWeighted,      ///< one QP, tracking tasks weighted (thesis ch. 6.6.2, Table 6.1)
  kHierarchical,  ///< strict priorities, level by level in the null space (Table 5.1)
};

/// Parameters of the whole-body controller (config/wbc.yaml, see wbc_config.h).
struct WbcSettings {
  WbcResolution resolution = WbcResolution::kWeighted;
  /// Least-squares weights w_i of Table 6.1; the cost is sum_i w_i^2 |A_i x - b_i|^2, i.e. w^2
  /// weights the Hessian (ratio swing : torso : force = 1e4 : 1 : 1e-4).
  double swingWeight = 100.0;
  double torsoWeight = 1.0;
  double forceWeight = 0.01;
  /// Coulomb friction coefficient; the WBC uses the inscribed four-sided pyramid (see
  /// wbc_tasks.h) with faces at mu / sqrt(2).
  double frictionCoefficient = 0.7;
  double minNormalForce = 0.0;  ///< [N] lower bound on the normal force of a stance foot
  /// |tau_j| <= torqueLimit [N m]; <= 0 takes the URDF effort limit of each joint.
  double torqueLimit = 0.0;
  /// Exponential CBF (6.37)-(6.38) on the URDF position limits shrunk by jointLimitMargin.
  double cbfGamma1 = 15.0;        ///< [1/s]
  double cbfGamma2 = 15.0;        ///< [1/s]
  double jointLimitMargin = 0.0;  ///< [rad]
  bool jointLimitBarrier = true;
  /// Swing task: qdd_des = qdd_ff + kp (q* - q) + kd (qd* - qd) in joint space.
  double swingKp = 200.0;  ///< [1/s^2]
  double swingKd = 25.0;   ///< [1/s]
  /// Stance PD torque around q* and the contact-consistent joint velocity [N m/rad, N m s/rad].
  double stanceKp = 10.0;
  double stanceKd = 1.0;
  /// Gain K of the swing integral term (6.39) [N m s/rad].
  double swingIntegralGain = 2.0;
  /// Tikhonov term eps |x|^2 relative to the mean Hessian diagonal of each QP (keeps every QP
  /// strictly convex where a task leaves directions free).
  double regularization = 1e-12;
};

WbcResolution parseWbcResolution(const std::string& name);  ///< "weighted" | "hierarchical"
const char* toString(WbcResolution resolution);

}  // namespace pmpc::wbc
