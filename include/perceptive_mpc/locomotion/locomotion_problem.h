#pragma once

#include <memory>
#include <string>

#include "ocs2_core/core/optimal_control_problem.h"
#include "ocs2_core/mpc/mpc.h"
#include "perceptive_mpc/locomotion/collision_constraint.h"
#include "perceptive_mpc/locomotion/gait.h"
#include "perceptive_mpc/locomotion/locomotion_costs.h"
#include "perceptive_mpc/locomotion/locomotion_reference.h"
#include "perceptive_mpc/locomotion/switched_model_dynamics.h"

namespace pmpc::locomotion {

struct LocomotionSettings {
  TorsoModelType torsoModel = TorsoModelType::ConfigurationDependent;
  TrackingWeights weights;
  ReferenceSettings references;
  double frictionCoefficient = 0.7;
  double frictionMu = 0.1, frictionDelta = 5.0;  ///< relaxed barrier (DESIGN.md)
  double footholdMu = 0.1, footholdDelta = 0.005;
  double jointMu = 0.1, jointDelta = 0.01;
  bool torqueLimits = true;  ///< torque rows of (6.20), tau = J' lambda per leg
  double torqueMu = 1.0, torqueDelta = 1.0;
  double torqueLimitScale = 1.0;  ///< of the URDF effort limits
  bool collisions = true;         ///< SDF collision term (6.23) (rows only with an SDF)
  CollisionSettings collision;
  double collisionMu = 2.5, collisionDelta = 0.005;
  double swingKp = 3.0;
  /// (6.24) terminal weight: S_LQR on the controllable subspace (true) or the projected stage
  /// Hessian (false, default: see config/locomotion.yaml).
  bool terminalLqr = false;
  double terrainMaxAge = 1.0;  ///< [s] older stamped terrain snapshots fall back to flat
  double horizon = 1.0;
  double dt = 0.015;
  int threads = 2;
  /// Constraint metric theta of the SQP filter line search (ocs2::ConstraintMetric).
  ocs2::ConstraintMetric thetaMetric = ocs2::ConstraintMetric::Ocs2;
  /// Mode-aware warm start of the real-time iteration (locomotion_initializer.h) installed as
  /// the shaped problem's initializer.
  bool warmStartInitializer = false;
};

/// The whole MPC problem of ch. 6.4: the unshaped problem (24/24) and its loopshaped version
/// (48/24) with tracking (6.16), loopshaping input cost (6.17, R from the tracking Hessian at the
/// nominal stance), relaxed barriers (6.19)-(6.22), equalities (6.25 ff.), terminal LQR (6.24).
struct LocomotionProblem {
  std::shared_ptr<const LocomotionModel> robot;
  std::shared_ptr<ReferenceHolder> references;
  std::shared_ptr<SwitchedModelDynamics> dynamics;
  std::shared_ptr<ocs2::OptimalControlProblem> original;
  std::shared_ptr<ocs2::OptimalControlProblem> shaped;
  ocs2::FilterRealization filter;
  Eigen::MatrixXd Rnu;
  Eigen::MatrixXd terminalWeight;  ///< S_LQR (48 x 48)
  /// How terminalWeight was obtained: "stage" (projected stage Hessian at the nominal stance,
  /// the default), "lqr" ((6.24) on the controllable subspace of the projected stance model,
  /// terminal_lqr.h; settings.terminalLqr), "stage_fallback" (the LQR had no solution) or
  /// "none" (the stance equalities could not be projected).
  std::string terminalWeightSource = "none";
  int terminalControllableDim = 0;  ///< dimension of that subspace (of 48)
};

LocomotionProblem makeLocomotionProblem(std::shared_ptr<const LocomotionModel> robot,
                                        const LocomotionSettings& settings);

/// Nominal standing state (48): base at the nominal height, nominal joints, filter states
/// holding lambda_z = m g / 4 per foot.
Eigen::VectorXd nominalStandingState(const LocomotionProblem& problem);

/// Original input u = [lambda; q_j_dot] of an augmented (X, nu) pair.
Eigen::VectorXd systemInput(const LocomotionProblem& problem, const Eigen::VectorXd& X,
                            const Eigen::VectorXd& nu);

/// Reference generation + gait schedule + ocs2::Mpc: one call per MPC update.
class LocomotionMpc {
 public:
  LocomotionMpc(std::shared_ptr<const LocomotionModel> robot, LocomotionSettings settings,
                double startTime, Gait gait);
  ocs2::MpcUpdate update(double t, const Eigen::VectorXd& X, const TwistCommand& command);
  /// The same, with the early touchdowns the execution measured (6.6.1): those legs are planned
  /// in contact from t on (withEarlyContacts), for the references and the MPC alike.
  ocs2::MpcUpdate update(double t, const Eigen::VectorXd& X, const TwistCommand& command,
                         const std::array<bool, 4>& earlyContacts);
  GaitSchedule& gaitSchedule() { return gaits_; }
  TerrainInterface& terrain() { return terrain_; }
  const ocs2::Policy& policy() const { return mpc_->policy(); }
  const LocomotionProblem& problem() const { return problem_; }
  const LocomotionTargets& lastTargets() const { return lastTargets_; }
  const ocs2::ModeSchedule& lastModeSchedule() const { return lastModes_; }
  ocs2::Mpc& mpc() { return *mpc_; }

 private:
  LocomotionSettings settings_;
  LocomotionProblem problem_;
  GaitSchedule gaits_;
  TerrainInterface terrain_;
  ReferenceGenerator generator_;
  std::unique_ptr<ocs2::Mpc> mpc_;
  LocomotionTargets lastTargets_;
  ocs2::ModeSchedule lastModes_;
};

}  // namespace pmpc::locomotion
