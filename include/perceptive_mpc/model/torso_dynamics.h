#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/model/model.h"

namespace pmpc::model {

/// Torso dynamics of the thesis, eqs. (6.7)-(6.8), for a quadruped whose legs are 3-joint chains
/// on the base (canonical order LF, RF, LH, RH x HAA, HFE, KFE):
///
///   [v_dot_B; w_dot_B] = M_B(q_j)^-1 ( tau_dist + sum_i J_B,i^T lambda_i - n_B(q, v) )
///
/// with M_Bj * qdd_j = 0 (the legs enter on velocity level only). M_B is the 6x6 composite
/// inertia of the whole robot in the base frame, n_B the top six rows of the nonlinear effects
/// (Coriolis, centrifugal, gravity). Conventions (state_layout.h): twist and acceleration
/// [linear; angular] in the BASE frame; contact forces lambda_i at the foot frames in WORLD
/// axes (12 = 4 feet x 3); the disturbance wrench [force; torque] acts at the base origin in
/// BASE axes (the top six rows of tau_dist in eq. (6.6)).
///
/// Constant part extracted from a Model (legs, base inertia, foot frames, nominal inertia).
struct TorsoModel {
  struct LegBody {
    Pose jointPlacement;
    Eigen::Vector3d axis;
    RigidInertia inertia;
  };
  struct Leg {
    std::array<LegBody, 3> bodies;  ///< hip, thigh, shank
    Pose footPlacement;             ///< foot frame in the shank frame
  };
  std::array<Leg, 4> legs;
  RigidInertia baseInertia;
  Eigen::Vector3d gravity;
  /// Single-rigid-body variant: composite inertia frozen at the nominal joint angles.
  Matrix6d nominalCompositeInertia;
};

/// Checks the leg structure (each foot frame on a 3-joint chain hanging from the base, joints
/// 3l..3l+2 for leg l) and extracts the constant data. ModelError otherwise.
TorsoModel makeTorsoModel(const Model& model, const std::vector<std::string>& footFrames,
                          const Eigen::VectorXd& nominalJointAngles);

using Vector12d = Eigen::Matrix<double, 12, 1>;
using Vector18d = Eigen::Matrix<double, 18, 1>;

/// Base acceleration and its derivatives. Columns of dEulerAngles: yaw, pitch, roll.
struct TorsoDynamicsDerivatives {
  Vector6d acceleration;
  Eigen::Matrix<double, 6, 3> byEulerAngles;
  Eigen::Matrix<double, 6, 12> byJointAngles;
  Eigen::Matrix<double, 6, 6> byBaseTwist;
  Eigen::Matrix<double, 6, 12> byJointVelocities;
  Eigen::Matrix<double, 6, 12> byContactForces;
  Eigen::Matrix<double, 6, 6> byDisturbance;
};

/// Base acceleration of eq. (6.7) at (q, v) (state_layout.h, 18 each).
Vector6d torsoAcceleration(const TorsoModel& torso, const Vector18d& q, const Vector18d& v,
                           const Vector12d& contactForces, const Vector6d& disturbance);

/// Same with all derivatives (forward-mode automatic differentiation per leg, see
/// src/model/leg_chain.h; the orientation, force and disturbance terms are analytic).
void torsoDynamicsDerivatives(const TorsoModel& torso, const Vector18d& q, const Vector18d& v,
                              const Vector12d& contactForces, const Vector6d& disturbance,
                              TorsoDynamicsDerivatives& out);

/// Single-rigid-body variant (thesis 6.4.2 / 7.x comparison): eq. (6.7) evaluated with the
/// composite inertia frozen at the nominal joint angles and zero joint velocities; only the foot
/// positions (lever arms of the contact forces) follow the actual joint angles.
Vector6d singleRigidBodyAcceleration(const TorsoModel& torso, const Vector18d& q,
                                     const Vector18d& v, const Vector12d& contactForces,
                                     const Vector6d& disturbance);
void singleRigidBodyDerivatives(const TorsoModel& torso, const Vector18d& q, const Vector18d& v,
                                const Vector12d& contactForces, const Vector6d& disturbance,
                                TorsoDynamicsDerivatives& out);

}  // namespace pmpc::model
