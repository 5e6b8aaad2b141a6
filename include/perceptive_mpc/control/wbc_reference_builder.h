#pragma once

#include <array>

#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"
#include "perceptive_mpc/model/torso_dynamics.h"
#include "pmpc_wbc/wbc_reference.h"

namespace pmpc::control {

/// What the executed policy commands at one tick, in robot terms (after u = u* + K dx and the
/// loopshaping filter outputs lambda = C s + D nu, qd_j = C s + D nu of eq. (6.9)).
struct ExecutedMotion {
  std::array<bool, 4> contacts{{true, true, true, true}};  ///< after the contact events
  wbc::Vector12d contactForces = wbc::Vector12d::Zero();   ///< world axes [N]
  wbc::Vector12d plannedJointPositions = wbc::Vector12d::Zero();
  wbc::Vector12d jointVelocities = wbc::Vector12d::Zero();  ///< executed qd_j [rad/s]
  /// Feed-forward qdd_j: numerical derivative of the planned joint velocities (thesis 6.6).
  wbc::Vector12d jointAccelerations = wbc::Vector12d::Zero();
};

/// WBC reference of thesis 6.6: torso acceleration from eq. (6.8) at the measured state with
/// the executed contact forces (forces of feet not in contact removed) and the disturbance
/// estimate, joint references and feed-forward from the plan.
wbc::WbcReference makeWbcReference(const model::TorsoModel& torso, const wbc::Vector18d& q,
                                   const wbc::Vector18d& v, const ExecutedMotion& motion,
                                   const wbc::Vector18d& disturbance);

/// Regaining motion of thesis 6.6.1 for a foot that planned contact but measured none: the leg
/// is treated as swinging (no force), holds its current joint angles and tracks the joint
/// velocities that move the foot straight down at `downwardSpeed` [m/s] (world) given the
/// measured base twist: J_leg qd = (0, 0, -speed) - J_base v_base. After forwardKinematics(q).
void applyRegainMotion(const model::Model& model, const model::Data& data, int footFrame, int leg,
                       const wbc::Vector18d& q, const wbc::Vector18d& v, double downwardSpeed,
                       wbc::WbcReference& reference);
/// The same with caller-owned Jacobian scratch (6 x nv): no allocation (400 Hz loop).
void applyRegainMotion(const model::Model& model, const model::Data& data, int footFrame, int leg,
                       const wbc::Vector18d& q, const wbc::Vector18d& v, double downwardSpeed,
                       wbc::WbcReference& reference,
                       Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian);

/// (qd*(t + dt) - qd*(t)) / dt, the feed-forward joint acceleration.
wbc::Vector12d jointAccelerationFeedForward(const wbc::Vector12d& velocityNow,
                                            const wbc::Vector12d& velocityNext, double dt);

/// Stance-hold fallback (no or stale policy): all four feet in contact, nominal joint angles,
/// weight split equally, and a torso acceleration PD towards the held base pose
/// (holdBasePose = q[0..5] when the fallback started):
///   a_lin = R^T kp (p_hold - p) - kd v_lin,  a_ang = kp log(R^T R_hold) - kd omega (base frame).
struct StanceHoldGains {
  double kp = 100.0;  ///< [1/s^2]
  double kd = 20.0;   ///< [1/s]
};
wbc::WbcReference stanceHoldReference(const wbc::Vector12d& nominalJointAngles, double totalMass,
                                      double gravity, const wbc::Vector18d& q,
                                      const wbc::Vector18d& v,
                                      const Eigen::Matrix<double, 6, 1>& holdBasePose,
                                      const StanceHoldGains& gains = {});

}  // namespace pmpc::control
