// Loopshaped policy execution (thesis (6.9)-(6.11), 6.6.1): the executed [lambda; qd_j] equals
// C_s s + D_s nu with nu = nu* + K (X - X*) computed here from known affine x*, nu*, K; the
// filter state follows a finely RK4-integrated filter (zero-order-hold nu, or zero executed force
// for regaining feet); layout conversion against pmpc_locomotion's inverse conversions.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "perceptive_mpc/control/loopshaped_policy_adapter.h"
#include "perceptive_mpc/model/robot_description.h"

namespace pmpc::control {
namespace {

constexpr int kNx = 48;
constexpr int kNu = 24;
constexpr double kDt = 1.0 / 400.0;

struct KnownPolicy {
  Eigen::VectorXd x0, x1, u0, u1;  // X*(t) = x0 + x1 t, nu*(t) = u0 + u1 t
  Eigen::MatrixXd k0, k1;          // K(t) = k0 + k1 t
  Eigen::VectorXd state(double t) const { return x0 + x1 * t; }
  Eigen::VectorXd input(double t) const { return u0 + u1 * t; }
  Eigen::MatrixXd gain(double t) const { return k0 + k1 * t; }
  std::shared_ptr<const ocs2::Policy> policy(double start, int nodes, double step) const {
    auto p = std::make_shared<ocs2::Policy>();
    for (int i = 0; i < nodes; ++i) {
      const double t = start + step * i;
      p->times.push_back(t);
      p->states.push_back(state(t));
      p->inputs.push_back(input(t));
      p->gains.push_back(gain(t));
    }
    return p;
  }
};

KnownPolicy makeKnownPolicy(std::mt19937& engine) {
  std::normal_distribution<double> n(0.0, 1.0);
  auto vec = [&](int size, double scale) {
    Eigen::VectorXd x(size);
    for (int i = 0; i < size; ++i)
      x[i] = scale * n(engine);
    return x;
  };
  auto mat = [&](double scale) {
    Eigen::MatrixXd m(kNu, kNx);
    for (int i = 0; i < m.size(); ++i)
      m.data()[i] = scale * n(engine);
    return m;
  };
  return {vec(kNx, 0.3), vec(kNx, 0.2), vec(kNu, 5.0), vec(kNu, 2.0), mat(0.5), mat(0.2)};
}

/// A realization with every coefficient different and nonzero A (exercises the exact hold).
ocs2::FilterRealization randomRealization(std::mt19937& engine) {
  std::uniform_real_distribution<double> u(0.5, 2.0);
  ocs2::FilterRealization r;
  r.A.resize(kNu);
  r.B.resize(kNu);
  r.C.resize(kNu);
  r.D.resize(kNu);
  for (int i = 0; i < kNu; ++i) {
    r.A[i] = -20.0 * u(engine);
    r.B[i] = u(engine);
    r.C[i] = 10.0 * u(engine);
    r.D[i] = 0.5 * u(engine);
  }
  return r;
}

std::shared_ptr<const model::TorsoModel> anymalTorso() {
  static const auto torso = [] {
    const model::RobotDescription description = model::loadRobotDescription();
    const model::Model robot = model::buildRobotModel(description);
    return std::make_shared<const model::TorsoModel>(
        model::makeTorsoModel(robot, description.footFrames, description.nominalJointAngles));
  }();
  return torso;
}

struct MeasuredState {
  wbc::Vector18d q, v;
};
MeasuredState randomMeasurement(std::mt19937& engine) {
  std::normal_distribution<double> n(0.0, 1.0);
  const model::RobotDescription description = model::loadRobotDescription();
  MeasuredState m;
  m.q = description.nominalConfiguration();
  for (int i = 0; i < 18; ++i) {
    m.q[i] += 0.1 * n(engine);
    m.v[i] = 0.3 * n(engine);
  }
  return m;
}

/// Thesis order [euler; p; omega_B; v_B; q_j], written out entry by entry.
Eigen::VectorXd switchedStateByHand(const MeasuredState& m) {
  Eigen::VectorXd x(24);
  for (int i = 0; i < 3; ++i) {
    x[i] = m.q[3 + i];
    x[3 + i] = m.q[i];
    x[6 + i] = m.v[3 + i];
    x[9 + i] = m.v[i];
  }
  for (int i = 0; i < 12; ++i)
    x[12 + i] = m.q[6 + i];
  return x;
}

/// nu = nu*(t) + K(t) (X - X*(t)) with X = [x measured; s], from the known affine functions.
Eigen::VectorXd expectedAuxiliaryInput(const KnownPolicy& known, const MeasuredState& m,
                                       const Eigen::VectorXd& s, double t) {
  Eigen::VectorXd X(kNx);
  X << switchedStateByHand(m), s;
  return known.input(t) + known.gain(t) * (X - known.state(t));
}

/// RK4 with many substeps of a scalar ODE s' = f(s) over kDt (independent of the adapter's
/// closed-form hold).
double integrateFinely(const std::function<double(double)>& f, double s) {
  const int steps = 200;
  const double h = kDt / steps;
  for (int i = 0; i < steps; ++i) {
    const double k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2), k4 = f(s + h * k3);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

TEST(LoopshapedPolicyAdapter, ExecutedInputIsFilterOutputOfFeedbackPolicy) {
  std::mt19937 engine(3);
  const KnownPolicy known = makeKnownPolicy(engine);
  const ocs2::FilterRealization r = randomRealization(engine);
  LoopshapedPolicyAdapter adapter(r, anymalTorso());
  Eigen::Matrix<double, 24, 1> s0;
  for (int i = 0; i < 24; ++i)
    s0[i] = 0.1 * (i - 12);
  adapter.resetFilterState(s0);
  const auto policy = known.policy(0.0, 11, 0.01);
  const std::array<bool, 4> all{{true, true, true, true}}, none{{false, false, false, false}};
  const MeasuredState m = randomMeasurement(engine);
  const wbc::Vector18d disturbance = wbc::Vector18d::Constant(0.5);
  const double t = 0.037;  // between nodes
  ASSERT_EQ(adapter.update(policy, t, m.q, m.v, all, none, disturbance), ExecutionStatus::kPolicy);

  Eigen::VectorXd X(kNx);
  X << switchedStateByHand(m), s0;
  const Eigen::VectorXd nu = expectedAuxiliaryInput(known, m, s0, t);
  const Eigen::VectorXd u = r.C.cwiseProduct(s0) + r.D.cwiseProduct(nu);
  EXPECT_LT((adapter.augmentedState() - X).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((adapter.executedInput() - u).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + u.norm()));
  EXPECT_LT((adapter.motion().contactForces - u.head(12)).cwiseAbs().maxCoeff(), 1e-9 * u.norm());
  EXPECT_LT((adapter.motion().jointVelocities - u.tail(12)).cwiseAbs().maxCoeff(), 1e-9 * u.norm());
  EXPECT_LT((adapter.reference().contactForces - u.head(12)).cwiseAbs().maxCoeff(),
            1e-9 * u.norm());
  EXPECT_LT((adapter.reference().jointVelocities - u.tail(12)).cwiseAbs().maxCoeff(),
            1e-9 * u.norm());

  // Planned 24-state and planned system input u* = C s* + D nu*.
  const Eigen::VectorXd xs = known.state(t);
  const Eigen::VectorXd uStar = r.C.cwiseProduct(xs.tail(24)) + r.D.cwiseProduct(known.input(t));
  EXPECT_LT((adapter.plannedState() - xs.head(24)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((adapter.plannedInput() - uStar).cwiseAbs().maxCoeff(), 1e-10 * uStar.norm());
  EXPECT_LT((adapter.reference().jointPositions - xs.segment(12, 12)).cwiseAbs().maxCoeff(), 1e-12);
  // X*, nu* affine: the planned qd_j has the constant slope C dX*_s/dt + D dnu*/dt.
  const Eigen::VectorXd slope =
      r.C.tail(12).cwiseProduct(known.x1.tail(12)) + r.D.tail(12).cwiseProduct(known.u1.tail(12));
  EXPECT_LT((adapter.reference().jointAccelerations - slope).cwiseAbs().maxCoeff(),
            1e-7 * (1.0 + slope.norm()));

  // Filter state advanced with nu held over the period: s' = A s + B nu, integrated finely.
  for (int i = 0; i < 24; ++i) {
    const double expected =
        integrateFinely([&](double s) { return r.A[i] * s + r.B[i] * nu[i]; }, s0[i]);
    EXPECT_NEAR(adapter.filterState()[i], expected, 1e-10 * (1.0 + std::abs(expected))) << i;
  }
}

TEST(LoopshapedPolicyAdapter, RegainingFootExecutesZeroForceAndPropagatesItsFilter) {
  std::mt19937 engine(8);
  const KnownPolicy known = makeKnownPolicy(engine);
  const ocs2::FilterRealization r = randomRealization(engine);
  LoopshapedPolicyAdapter adapter(r, anymalTorso());
  Eigen::Matrix<double, 24, 1> s;
  for (int i = 0; i < 24; ++i)
    s[i] = 0.2 + 0.05 * i;
  adapter.resetFilterState(s);
  const auto policy = known.policy(0.0, 11, 0.01);
  const std::array<bool, 4> planned{{true, true, true, true}};
  const std::array<bool, 4> zeroForce{{false, true, false, false}};  // RF planned, not measured
  const MeasuredState m = randomMeasurement(engine);
  const wbc::Vector18d disturbance = wbc::Vector18d::Zero();
  for (int tick = 0; tick < 5; ++tick) {
    const double t = 0.01 + kDt * tick;
    ASSERT_EQ(adapter.update(policy, t, m.q, m.v, planned, zeroForce, disturbance),
              ExecutionStatus::kPolicy);
    const Eigen::VectorXd nu = expectedAuxiliaryInput(known, m, s, t);
    const Eigen::VectorXd u = r.C.cwiseProduct(s) + r.D.cwiseProduct(nu);
    for (int i = 0; i < 24; ++i) {
      const bool zero = i >= 3 && i < 6;
      const double expectedInput = zero ? 0.0 : u[i];
      EXPECT_NEAR(adapter.executedInput()[i], expectedInput, 1e-9 * (1.0 + u.norm())) << i;
      // Filter under zero output (nu = -C s / D) or under the held nu, integrated finely.
      const double expectedState =
          zero ? integrateFinely([&](double x) { return (r.A[i] - r.B[i] * r.C[i] / r.D[i]) * x; },
                                 s[i])
               : integrateFinely([&](double x) { return r.A[i] * x + r.B[i] * nu[i]; }, s[i]);
      EXPECT_NEAR(adapter.filterState()[i], expectedState, 1e-10 * (1.0 + std::abs(expectedState)))
          << "tick " << tick << " entry " << i;
      s[i] = expectedState;
    }
    EXPECT_FALSE(adapter.reference().contact[1]);
    EXPECT_TRUE(adapter.reference().contact[0]);
    EXPECT_EQ(adapter.reference().contactForces.segment<3>(3).norm(), 0.0);
  }
}

TEST(LoopshapedPolicyAdapter, ThesisForceFilterDecaysAtItsPoleWithZeroForce) {
  // 4s/(s+100) inverted: A = 0, B = 1, C = 25, D = 1/4 (6.9). Zero executed force gives
  // s' = -100 s: s(t + dt) = exp(-100 dt) s(t).
  std::vector<ocs2::ShapingFilter> filters(12, ocs2::ShapingFilter::highPass(4.0, 100.0));
  filters.resize(24, ocs2::ShapingFilter::highPass(3.0, 50.0));
  const ocs2::FilterRealization r = ocs2::realizeInverseShaping(filters);
  ASSERT_NEAR(r.C[0], 25.0, 1e-12);
  ASSERT_NEAR(r.D[0], 0.25, 1e-12);
  std::mt19937 engine(12);
  const KnownPolicy known = makeKnownPolicy(engine);
  LoopshapedPolicyAdapter adapter(r, anymalTorso());
  Eigen::Matrix<double, 24, 1> s = Eigen::Matrix<double, 24, 1>::Constant(1.5);
  adapter.resetFilterState(s);
  const MeasuredState m = randomMeasurement(engine);
  const std::array<bool, 4> zeroForce{{true, true, true, true}};
  ASSERT_EQ(adapter.update(known.policy(0.0, 3, 0.05), 0.02, m.q, m.v, zeroForce, zeroForce,
                           wbc::Vector18d::Zero()),
            ExecutionStatus::kPolicy);
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(adapter.filterState()[i], 1.5 * std::exp(-100.0 * kDt), 1e-12);
    EXPECT_NEAR(adapter.executedInput()[i], 0.0, 1e-12);
  }
}

TEST(LoopshapedPolicyAdapter, AbsentOrStalePolicyHoldsTheFilterState) {
  std::mt19937 engine(5);
  const KnownPolicy known = makeKnownPolicy(engine);
  LoopshapedPolicyAdapter adapter(randomRealization(engine), anymalTorso());
  const Eigen::Matrix<double, 24, 1> s = Eigen::Matrix<double, 24, 1>::Constant(0.7);
  adapter.resetFilterState(s);
  const MeasuredState m = randomMeasurement(engine);
  const std::array<bool, 4> all{{true, true, true, true}}, none{{false, false, false, false}};
  EXPECT_EQ(adapter.update(nullptr, 0.0, m.q, m.v, all, none, wbc::Vector18d::Zero()),
            ExecutionStatus::kNoPolicy);
  EXPECT_EQ(
      adapter.update(known.policy(0.0, 11, 0.1), 0.5, m.q, m.v, all, none, wbc::Vector18d::Zero()),
      ExecutionStatus::kStalePolicy);
  EXPECT_EQ(adapter.filterState(), s);
  EXPECT_EQ(adapter.executor().fallbackCount(), 2);
}

TEST(LoopshapedPolicyAdapter, RejectsBadRealizationAndPolicyDimensions) {
  std::mt19937 engine(6);
  ocs2::FilterRealization r = randomRealization(engine);
  r.D[7] = 0.0;
  EXPECT_THROW(LoopshapedPolicyAdapter(r, anymalTorso()), std::invalid_argument);
  r = randomRealization(engine);
  r.C.resize(12);
  EXPECT_THROW(LoopshapedPolicyAdapter(r, anymalTorso()), std::invalid_argument);
  EXPECT_THROW(LoopshapedPolicyAdapter(randomRealization(engine), nullptr), std::invalid_argument);
  // A 24-state (unshaped) policy is refused with a message, not misread.
  LoopshapedPolicyAdapter adapter(randomRealization(engine), anymalTorso());
  auto policy = std::make_shared<ocs2::Policy>();
  policy->times = {0.0, 1.0};
  policy->states = {Eigen::VectorXd::Zero(24), Eigen::VectorXd::Zero(24)};
  policy->inputs = {Eigen::VectorXd::Zero(24), Eigen::VectorXd::Zero(24)};
  policy->gains = {Eigen::MatrixXd::Zero(24, 24), Eigen::MatrixXd::Zero(24, 24)};
  const MeasuredState m = randomMeasurement(engine);
  const std::array<bool, 4> all{{true, true, true, true}}, none{{false, false, false, false}};
  EXPECT_THROW(adapter.update(policy, 0.01, m.q, m.v, all, none, wbc::Vector18d::Zero()),
               std::invalid_argument);
}

TEST(LoopshapedPolicyAdapter, SwitchedStateConversionInvertsLocomotionConversions) {
  std::mt19937 engine(2);
  const MeasuredState m = randomMeasurement(engine);
  Eigen::VectorXd x(24);
  toSwitchedModelState(m.q, m.v, x);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(24);
  u.tail(12) = m.v.tail(12);
  EXPECT_EQ(locomotion::toModelConfiguration(x), m.q);
  EXPECT_EQ(locomotion::toModelVelocity(x, u), m.v);
}

}  // namespace
}  // namespace pmpc::control
