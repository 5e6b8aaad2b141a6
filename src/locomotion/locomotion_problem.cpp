#include "perceptive_mpc/locomotion/locomotion_problem.h"

#include "ocs2_core/constraint/equality_projection.h"
#include "ocs2_core/constraint/soft_inequality.h"
#include "ocs2_core/cost/quadratic_cost.h"
#include "perceptive_mpc/locomotion/diagonal_least_squares_cost.h"
#include "perceptive_mpc/locomotion/joint_limit_barrier_cost.h"
#include "perceptive_mpc/locomotion/locomotion_constraints.h"
#include "perceptive_mpc/locomotion/locomotion_initializer.h"
#include "perceptive_mpc/locomotion/loopshaped_barrier_cost.h"
#include "perceptive_mpc/locomotion/loopshaped_stage_cost.h"
#include "perceptive_mpc/locomotion/terminal_lqr.h"
#include "perceptive_mpc/locomotion/torque_limit_constraint.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

namespace {
Eigen::VectorXd nominalOriginalState(const LocomotionModel& robot) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(S::kStateDim);
  x[S::kPosition + 2] = robot.description.nominalBaseHeight;
  x.segment<12>(S::kJoints) = robot.description.nominalJointAngles;
  return x;
}
/// (6.24) in the loopshaped variables: 1/2 (X - X_ref)' S (X - X_ref) with X_ref = [x_ref(T);
/// filter states that reproduce u_ref(T) at zero auxiliary input]. The targets are the
/// original-size ones (24/24), as everywhere in the loopshaped problem.
class ShapedTerminalCost : public ocs2::TerminalCost {
 public:
  ShapedTerminalCost(Eigen::MatrixXd S, Eigen::VectorXd C) : S_(std::move(S)), C_(std::move(C)) {}
  double value(const ocs2::StageInfo& info, const ocs2::vector_t& x) const override {
    Scratch& s = scratch();
    deviation(info, x, s);
    s.gradient.noalias() = S_ * s.dx;
    return 0.5 * s.dx.dot(s.gradient);
  }
  void addQuadraticApproximation(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                 ocs2::ScalarFunctionQuadraticApproximation& acc) const override {
    Scratch& s = scratch();
    deviation(info, x, s);
    s.gradient.noalias() = S_ * s.dx;
    acc.f += 0.5 * s.dx.dot(s.gradient);
    acc.dfdx += s.gradient;
    acc.dfdxx += S_;
  }

 private:
  struct Scratch {
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(48), gradient = Eigen::VectorXd::Zero(48),
                    xr = Eigen::VectorXd::Zero(24), ur = Eigen::VectorXd::Zero(24);
  };
  static Scratch& scratch() {
    thread_local Scratch s;  // terms are const and shared by the worker threads
    return s;
  }
  /// dx = X - X_ref without allocating.
  void deviation(const ocs2::StageInfo& info, const ocs2::vector_t& x, Scratch& s) const {
    if (info.targets && !info.targets->empty()) {
      info.targets->stateAt(info.time, s.xr);
      info.targets->inputAt(info.time, s.ur);
      s.dx.head<24>() = x.head<24>() - s.xr;
      s.dx.tail<24>() = x.tail<24>() - s.ur.cwiseQuotient(C_);
    } else {
      s.dx = x;
    }
  }
  Eigen::MatrixXd S_;
  Eigen::VectorXd C_;
};

Eigen::VectorXd nominalOriginalInput(const LocomotionModel& robot) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(S::kInputDim);
  for (int l = 0; l < kNumLegs; ++l)
    u[3 * l + 2] = robot.totalMass * 9.81 / 4.0;
  return u;
}
}  // namespace

LocomotionProblem makeLocomotionProblem(std::shared_ptr<const LocomotionModel> robot,
                                        const LocomotionSettings& settings) {
  LocomotionProblem p;
  p.robot = robot;
  p.references = std::make_shared<ReferenceHolder>();
  p.dynamics = std::make_shared<SwitchedModelDynamics>(robot->torso, settings.torsoModel);
  p.original = std::make_shared<ocs2::OptimalControlProblem>();
  p.original->dynamics = p.dynamics;
  auto residual = std::make_shared<TrackingResidual>(robot, p.references);
  const Eigen::MatrixXd W = settings.weights.diagonal().asDiagonal();
  p.original->stageCosts.push_back(
      std::make_shared<DiagonalLeastSquaresCost>(residual, settings.weights.diagonal()));
  p.original->equalityConstraints.push_back(
      std::make_shared<ContactEqualityConstraint>(robot, p.references, settings.swingKp));
  p.original->softInequalities.push_back(std::make_shared<ocs2::RelaxedBarrierCost>(
      std::make_shared<FrictionConeConstraint>(p.references, settings.frictionCoefficient),
      Eigen::VectorXd::Constant(1, settings.frictionMu),
      Eigen::VectorXd::Constant(1, settings.frictionDelta)));
  p.original->softInequalities.push_back(std::make_shared<ocs2::RelaxedBarrierCost>(
      std::make_shared<FootholdConstraint>(robot, p.references),
      Eigen::VectorXd::Constant(1, settings.footholdMu),
      Eigen::VectorXd::Constant(1, settings.footholdDelta)));
  // Joint position/velocity rows of (6.20): a diagonal barrier cost (same model as
  // RelaxedBarrierCost(JointLimitConstraint), without its dense products).
  p.original->stageCosts.push_back(
      std::make_shared<JointLimitBarrierCost>(*robot, settings.jointMu, settings.jointDelta));
  if (settings.collisions) {
    p.original->softInequalities.push_back(std::make_shared<ocs2::RelaxedBarrierCost>(
        std::make_shared<CollisionConstraint>(robot, p.references, settings.collision),
        Eigen::VectorXd::Constant(1, settings.collisionMu),
        Eigen::VectorXd::Constant(1, settings.collisionDelta)));
  }
  if (settings.torqueLimits) {
    p.original->softInequalities.push_back(std::make_shared<ocs2::RelaxedBarrierCost>(
        std::make_shared<TorqueLimitConstraint>(robot, settings.torqueLimitScale),
        Eigen::VectorXd::Constant(1, settings.torqueMu),
        Eigen::VectorXd::Constant(1, settings.torqueDelta)));
  }

  // (6.17): R from the tracking Hessian w.r.t. lambda and q_j_dot at the nominal stance.
  const Eigen::VectorXd x0 = nominalOriginalState(*robot), u0 = nominalOriginalInput(*robot);
  ocs2::StageInfo info;
  info.mode = kStanceMode;
  ocs2::VectorFunctionLinearApproximation lin;
  residual->residualLinearization(info, x0, u0, lin);
  const Eigen::MatrixXd Huu = lin.dfdu.transpose() * W * lin.dfdu;
  p.Rnu = Eigen::MatrixXd::Zero(24, 24);
  p.Rnu.topLeftCorner<12, 12>() = Huu.topLeftCorner<12, 12>();
  p.Rnu.bottomRightCorner<12, 12>() = Huu.bottomRightCorner<12, 12>();

  const auto filters = locomotionShapingFilters();
  p.filter = ocs2::realizeInverseShaping(filters);
  // Placeholder terminal cost (extended by the loopshaping), replaced by S_LQR below.
  p.original->terminalCosts.push_back(
      std::make_shared<ocs2::QuadraticTerminalCost>(Eigen::MatrixXd::Zero(24, 24)));
  p.shaped =
      ocs2::makeLoopshapingProblem(p.original, filters, ocs2::LoopshapingPattern::Inverse, p.Rnu);
  // Tracking and joint limits: their models mapped entry by entry into (X, nu) instead of
  // through ocs2's dense wrapper (loopshaped_stage_cost.h); same sums, same order.
  for (std::size_t i = 0; i < p.original->stageCosts.size(); ++i) {
    if (auto loopshapable =
            std::dynamic_pointer_cast<const LoopshapableStageCost>(p.original->stageCosts[i]))
      p.shaped->stageCosts[i] = std::make_shared<LoopshapedStageCost>(loopshapable, p.filter);
  }
  // Same barrier model, built in the original variables where each row touches few entries
  // (loopshaped_barrier_cost.h); the augmented constraint stays for constraint()/minimumValue().
  for (std::size_t i = 0; i < p.shaped->softInequalities.size(); ++i) {
    const auto& augmented = p.shaped->softInequalities[i];
    p.shaped->softInequalities[i] = std::make_shared<LoopshapedBarrierCost>(
        augmented->constraintPtr(), p.original->softInequalities[i]->constraintPtr(), p.filter,
        augmented->mu(), augmented->delta());
  }

  // (6.24): S_LQR of the loopshaped model at the nominal stance, equalities projected.
  Eigen::VectorXd X0(48), V0 = Eigen::VectorXd::Zero(24);
  X0 << x0, u0.cwiseQuotient(p.filter.C);
  p.terminalWeight = Eigen::MatrixXd::Zero(48, 48);
  {
    // No foot references: stance rows only, foot tracking errors zero at the nominal stance.
    ocs2::TargetTrajectories targets = ocs2::TargetTrajectories::constant(x0, u0);
    info.targets = &targets;
    ocs2::VectorFunctionLinearApproximation dyn, eq;
    p.shaped->dynamics->flowMapLinearization(info, X0, V0, dyn);
    p.shaped->equalityConstraints.front()->linearization(info, X0, V0, eq);
    ocs2::ScalarFunctionQuadraticApproximation cost;
    cost.setZero(48, 24);
    for (const auto& c : p.shaped->stageCosts)
      c->addQuadraticApproximation(info, X0, V0, cost);
    ocs2::EqualityProjectionWorkspace ws;
    ocs2::EqualityProjection proj;
    if (ocs2::computeEqualityProjection(eq, ws, proj)) {
      ocs2::ScalarFunctionQuadraticApproximation projected;
      ocs2::VectorFunctionLinearApproximation projectedDyn;
      ocs2::projectQuadraticCost(cost, proj, projected);
      ocs2::projectLinearDynamics(dyn, proj, projectedDyn);
      // Default: the projected stage Hessian (one second of the running cost at x(T)).
      p.terminalWeight = 0.5 * (projected.dfdxx + projected.dfdxx.transpose());
      p.terminalWeightSource = "stage";
      if (settings.terminalLqr) {
        try {
          // The stance foot positions are fixed by the projected equalities but still tracked:
          // uncontrollable and costed, so the full-space LQR has no finite solution. Solve it
          // on the controllable subspace (terminal_lqr.h).
          const ControllableLqr lqr =
              controllableSubspaceLqr(projectedDyn.dfdx, projectedDyn.dfdu, projected.dfdxx,
                                      projected.dfduu, projected.dfdux, settings.dt);
          p.terminalWeight = lqr.S;
          p.terminalWeightSource = "lqr";
          p.terminalControllableDim = static_cast<int>(lqr.basis.cols());
        } catch (const std::exception&) {
          p.terminalWeightSource = "stage_fallback";  // no reduced solution either
        }
      }
    }
  }
  p.shaped->terminalCosts.clear();
  p.shaped->terminalCosts.push_back(
      std::make_shared<ShapedTerminalCost>(p.terminalWeight, p.filter.C));
  if (settings.warmStartInitializer)
    p.shaped->initializer =
        std::make_shared<LocomotionInitializer>(robot->totalMass * 9.81, p.filter);
  return p;
}

Eigen::VectorXd nominalStandingState(const LocomotionProblem& p) {
  Eigen::VectorXd X(48);
  X << nominalOriginalState(*p.robot), nominalOriginalInput(*p.robot).cwiseQuotient(p.filter.C);
  return X;
}

Eigen::VectorXd systemInput(const LocomotionProblem& p, const Eigen::VectorXd& X,
                            const Eigen::VectorXd& nu) {
  return ocs2::loopshapingSystemInput(p.filter, ocs2::LoopshapingPattern::Inverse, 24, X, nu);
}

LocomotionMpc::LocomotionMpc(std::shared_ptr<const LocomotionModel> robot,
                             LocomotionSettings settings, double startTime, Gait gait)
    : settings_(settings),
      problem_(makeLocomotionProblem(robot, settings)),
      gaits_(startTime, std::move(gait)),
      generator_(robot, settings.references) {
  terrain_.setMaxAge(settings.terrainMaxAge);
  ocs2::SqpSettings sqp;
  sqp.dt = settings.dt;
  sqp.numThreads = settings.threads;
  sqp.constraintMetric = settings.thetaMetric;
  ocs2::MpcSettings mpcSettings;
  mpcSettings.horizon = settings.horizon;
  mpc_ = std::make_unique<ocs2::Mpc>(problem_.shaped, sqp, mpcSettings);
}

ocs2::MpcUpdate LocomotionMpc::update(double t, const Eigen::VectorXd& X,
                                      const TwistCommand& command) {
  return update(t, X, command, {{false, false, false, false}});
}

ocs2::MpcUpdate LocomotionMpc::update(double t, const Eigen::VectorXd& X,
                                      const TwistCommand& command,
                                      const std::array<bool, 4>& earlyContacts) {
  const double tf = t + settings_.horizon;
  gaits_.prune(t - 2.0);
  const ocs2::ModeSchedule longModes =
      withEarlyContacts(gaits_.modeSchedule(t, tf + 1.0), t, earlyContacts);
  lastTargets_ = generator_.update(t, tf, X, command, longModes, terrain_);
  problem_.references->feet = lastTargets_.feet;
  lastModes_ = withEarlyContacts(gaits_.modeSchedule(t, tf), t, earlyContacts);
  return mpc_->update(t, X, lastTargets_.targets, lastModes_);
}

}  // namespace pmpc::locomotion
