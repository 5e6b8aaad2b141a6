// Switched model (6.5)-(6.11) and its loopshaping augmentation (6.9)-(6.10): derivatives vs
// central finite differences, Euler-rate kinematics vs the rotation matrix, filter constants.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "ocs2_core/cost/quadratic_cost.h"
#include "ocs2_core/dynamics/discretization.h"
#include "perceptive_mpc/locomotion/euler_rates.h"
#include "perceptive_mpc/locomotion/locomotion_model.h"
#include "perceptive_mpc/locomotion/switched_model_dynamics.h"
#include "perceptive_mpc/model/euler_zyx.h"

using namespace pmpc::locomotion;
using S = SwitchedModelState;

namespace {
const LocomotionModel& robot() {
  static const LocomotionModel m = makeLocomotionModel();
  return m;
}

Eigen::VectorXd randomState(unsigned seed) {
  std::srand(seed);
  Eigen::VectorXd x = 0.3 * Eigen::VectorXd::Random(S::kStateDim);
  x.segment<3>(S::kPosition) += Eigen::Vector3d(0.1, -0.2, 0.55);
  x.segment<12>(S::kJoints) += robot().description.nominalJointAngles;
  return x;
}

Eigen::VectorXd randomInput() {
  Eigen::VectorXd u = Eigen::VectorXd::Random(S::kInputDim);
  u.segment<12>(S::kForces) *= 60.0;
  for (int l = 0; l < 4; ++l)
    u[3 * l + 2] += 120.0;
  return u;
}

/// Central differences of flowMap w.r.t. x and u.
void finiteDifference(const ocs2::SystemDynamics& f, const Eigen::VectorXd& x,
                      const Eigen::VectorXd& u, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  const double h = 1e-6;
  ocs2::StageInfo info;
  const int nx = static_cast<int>(x.size()), nu = static_cast<int>(u.size());
  A.resize(nx, nx);
  B.resize(nx, nu);
  Eigen::VectorXd fp, fm;
  for (int i = 0; i < nx; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    f.flowMap(info, xp, u, fp);
    f.flowMap(info, xm, u, fm);
    A.col(i) = (fp - fm) / (2 * h);
  }
  for (int i = 0; i < nu; ++i) {
    Eigen::VectorXd up = u, um = u;
    up[i] += h;
    um[i] -= h;
    f.flowMap(info, x, up, fp);
    f.flowMap(info, x, um, fm);
    B.col(i) = (fp - fm) / (2 * h);
  }
}

double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

/// The 48-state loopshaped switched model (inverse realization) with placeholder costs.
std::shared_ptr<ocs2::OptimalControlProblem> shapedProblem() {
  auto original = std::make_shared<ocs2::OptimalControlProblem>();
  original->dynamics = std::make_shared<SwitchedModelDynamics>(
      robot().torso, TorsoModelType::ConfigurationDependent);
  original->stageCosts.push_back(std::make_shared<ocs2::QuadraticStageCost>(
      Eigen::MatrixXd::Identity(24, 24), Eigen::MatrixXd::Identity(24, 24)));
  original->terminalCosts.push_back(
      std::make_shared<ocs2::QuadraticTerminalCost>(Eigen::MatrixXd::Identity(24, 24)));
  return ocs2::makeLoopshapingProblem(original, locomotionShapingFilters(),
                                      ocs2::LoopshapingPattern::Inverse,
                                      Eigen::MatrixXd::Identity(24, 24));
}
}  // namespace

TEST(EulerRates, IntegratesTheRotationOfABodyRate) {
  const Eigen::Vector3d ypr(0.4, -0.3, 0.7), omega(0.5, -1.2, 0.8);
  const double h = 1e-6;
  // R(theta + T omega h) = R(theta) exp(omega^ h) + O(h^2)
  const Eigen::Matrix3d lhs =
      pmpc::model::rotationFromEulerZyx(ypr + h * eulerRatesFromBodyRates(ypr) * omega);
  const Eigen::Matrix3d rhs = pmpc::model::rotationFromEulerZyx(ypr) *
                              Eigen::AngleAxisd(h * omega.norm(), omega.normalized()).matrix();
  EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT(
      (eulerRatesFromBodyRates(ypr) * bodyRatesFromEulerRates(ypr) - Eigen::Matrix3d::Identity())
          .norm(),
      1e-12);
  // Derivative of T omega vs central differences.
  Eigen::Matrix3d fd;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d p = ypr, m = ypr;
    p[k] += 1e-6;
    m[k] -= 1e-6;
    fd.col(k) = (eulerRatesFromBodyRates(p) * omega - eulerRatesFromBodyRates(m) * omega) / 2e-6;
  }
  EXPECT_LT((eulerRatesDerivative(ypr, omega) - fd).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(SwitchedModelDynamics, JacobiansMatchFiniteDifferences) {
  for (auto type : {TorsoModelType::ConfigurationDependent, TorsoModelType::SingleRigidBody}) {
    SwitchedModelDynamics dynamics(robot().torso, type);
    pmpc::model::Vector6d wrench;
    wrench << 10.0, -5.0, 3.0, 1.0, 2.0, -1.5;
    dynamics.setDisturbance(wrench);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Eigen::VectorXd x = randomState(seed), u = randomInput();
      ocs2::VectorFunctionLinearApproximation lin;
      dynamics.flowMapLinearization({}, x, u, lin);
      Eigen::VectorXd f;
      dynamics.flowMap({}, x, u, f);
      EXPECT_LT((lin.f - f).cwiseAbs().maxCoeff(), 1e-12);
      Eigen::MatrixXd A, B;
      finiteDifference(dynamics, x, u, A, B);
      EXPECT_LT(relativeError(lin.dfdx, A), 1e-6) << "seed " << seed;
      EXPECT_LT(relativeError(lin.dfdu, B), 1e-6) << "seed " << seed;
    }
  }
}

TEST(SwitchedModelDynamics, StandingEquilibriumWithWeightSharedByFourFeet) {
  // At the nominal stance with lambda_z = m g / 4 per foot the base must not accelerate
  // vertically; the configuration-dependent and single-rigid-body variants agree there.
  const auto& r = robot();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(S::kStateDim);
  x[S::kPosition + 2] = r.description.nominalBaseHeight;
  x.segment<12>(S::kJoints) = r.description.nominalJointAngles;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(S::kInputDim);
  for (int l = 0; l < 4; ++l)
    u[3 * l + 2] = r.totalMass * 9.81 / 4.0;
  Eigen::VectorXd f1, f2;
  SwitchedModelDynamics(r.torso, TorsoModelType::ConfigurationDependent).flowMap({}, x, u, f1);
  SwitchedModelDynamics(r.torso, TorsoModelType::SingleRigidBody).flowMap({}, x, u, f2);
  // The base origin is not the COM: a small angular/linear coupling remains (< 1 % of g).
  EXPECT_NEAR(f1[S::kLinearVelocity + 2], 0.0, 0.02);
  EXPECT_LT((f1 - f2).cwiseAbs().maxCoeff(), 1e-9);
  // A disturbance force along base x accelerates the base by F / m (no rotation at rest when
  // the force acts along... only check the linear x part against the mass).
  SwitchedModelDynamics disturbed(r.torso, TorsoModelType::ConfigurationDependent);
  pmpc::model::Vector6d wrench = pmpc::model::Vector6d::Zero();
  wrench[2] = 50.0;
  disturbed.setDisturbance(wrench);
  Eigen::VectorXd f3;
  disturbed.flowMap({}, x, u, f3);
  // Vertical force through the base origin: linear acceleration change is >= F/m (the composite
  // inertia couples rotation when the COM is not at the origin, so compare the vertical only).
  EXPECT_GT(f3[S::kLinearVelocity + 2], 0.5 * 50.0 / r.totalMass);
}

TEST(Loopshaping, FilterConstantsOfTheThesisAndAugmentedJacobians) {
  const auto filters = locomotionShapingFilters();
  const auto s = ocs2::realizeInverseShaping(filters);
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(s.A[i], 0.0, 1e-15);
    EXPECT_NEAR(s.B[i], 1.0, 1e-15);
    EXPECT_NEAR(s.C[i], 100.0 / 4.0, 1e-12);
    EXPECT_NEAR(s.D[i], 1.0 / 4.0, 1e-15);
    EXPECT_NEAR(s.C[12 + i], 50.0 / 3.0, 1e-12);
    EXPECT_NEAR(s.D[12 + i], 1.0 / 3.0, 1e-15);
  }
  const auto shaped = shapedProblem();
  ASSERT_EQ(shaped->stateDim(), 48);
  ASSERT_EQ(shaped->inputDim(), 24);
  Eigen::VectorXd X(48);
  X << randomState(7), 10.0 * Eigen::VectorXd::Random(24);
  const Eigen::VectorXd V = Eigen::VectorXd::Random(24);
  ocs2::VectorFunctionLinearApproximation lin;
  shaped->dynamics->flowMapLinearization({}, X, V, lin);
  Eigen::MatrixXd A, B;
  finiteDifference(*shaped->dynamics, X, V, A, B);
  EXPECT_LT(relativeError(lin.dfdx, A), 1e-6);
  EXPECT_LT(relativeError(lin.dfdu, B), 1e-6);
  // (6.11): q_j_dot = C_j s_j + D_j nu_j, s_dot = nu.
  EXPECT_NEAR(lin.f[12], 50.0 / 3.0 * X[36] + V[12] / 3.0, 1e-9);
  EXPECT_NEAR(lin.f[24], V[0], 1e-12);
}

// The RK2 sensitivities of the 48-state model use the sparsity of its rows (filter rows
// s' = nu, joint rows q' = C s + D nu): same A, B as the generic dense stage recursion and as
// central differences of the discrete map.
TEST(Loopshaping, StructuredRk2SensitivitiesMatchTheDenseRecursionAndFiniteDifferences) {
  const auto shaped = shapedProblem();
  for (unsigned seed : {3u, 11u}) {
    Eigen::VectorXd X(48);
    X << randomState(seed),
        randomInput().cwiseQuotient(ocs2::realizeInverseShaping(locomotionShapingFilters()).C);
    const Eigen::VectorXd V = Eigen::VectorXd::Random(24);
    ocs2::StageInfo info;
    info.time = 0.3;
    const double dt = 0.015;
    ocs2::DiscretizationWorkspace ws, wsRef;
    ws.resize(48, 24);
    ocs2::VectorFunctionLinearApproximation lin, ref;
    ocs2::discreteFlowLinearization(*shaped->dynamics, ocs2::IntegratorType::RK2, info, dt, X, V,
                                    ws, lin);
    ocs2::discreteFlowLinearizationByStages(*shaped->dynamics, ocs2::IntegratorType::RK2, info, dt,
                                            X, V, wsRef, ref);
    EXPECT_LT((lin.f - ref.f).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + ref.f.cwiseAbs().maxCoeff()));
    EXPECT_LT(relativeError(lin.dfdx, ref.dfdx), 1e-14);
    EXPECT_LT(relativeError(lin.dfdu, ref.dfdu), 1e-14);
    // Central differences of the discrete map (x_{k+1} of discreteFlow).
    const double h = 1e-6;
    Eigen::MatrixXd A(48, 48), B(48, 24);
    Eigen::VectorXd fp, fm;
    for (int i = 0; i < 72; ++i) {
      Eigen::VectorXd Xp = X, Xm = X, Vp = V, Vm = V;
      (i < 48 ? Xp[i] : Vp[i - 48]) += h;
      (i < 48 ? Xm[i] : Vm[i - 48]) -= h;
      ocs2::discreteFlow(*shaped->dynamics, ocs2::IntegratorType::RK2, info, dt, Xp, Vp, ws, fp);
      ocs2::discreteFlow(*shaped->dynamics, ocs2::IntegratorType::RK2, info, dt, Xm, Vm, ws, fm);
      (i < 48 ? A.col(i) : B.col(i - 48)) = (fp - fm) / (2 * h);
    }
    EXPECT_LT(relativeError(lin.dfdx, A), 1e-7);
    EXPECT_LT(relativeError(lin.dfdu, B), 1e-7);
  }
}
