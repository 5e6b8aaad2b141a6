#include "perceptive_mpc/control/loopshaped_policy_adapter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pmpc::control {

namespace {
using State = locomotion::SwitchedModelState;
constexpr int kNx = State::kStateDim;
constexpr int kNu = State::kInputDim;

/// exp(a dt) and its zero-order-hold input factor (exp(a dt) - 1) / a (-> dt for a = 0).
void zeroOrderHold(double a, double dt, double& transition, double& inputFactor) {
  transition = std::exp(a * dt);
  inputFactor = std::abs(a * dt) < 1e-9 ? dt * (1.0 + 0.5 * a * dt) : (transition - 1.0) / a;
}
}  // namespace

void toSwitchedModelState(const wbc::Vector18d& q, const wbc::Vector18d& v,
                          Eigen::Ref<Eigen::VectorXd> x) {
  if (x.size() < kNx) {
    throw std::invalid_argument("toSwitchedModelState: x needs at least 24 entries");
  }
  x.segment<3>(State::kEuler) = q.segment<3>(3);
  x.segment<3>(State::kPosition) = q.head<3>();
  x.segment<3>(State::kAngularVelocity) = v.segment<3>(3);
  x.segment<3>(State::kLinearVelocity) = v.head<3>();
  x.segment<12>(State::kJoints) = q.tail<12>();
}

LoopshapedPolicyAdapter::LoopshapedPolicyAdapter(ocs2::FilterRealization inverseShaping,
                                                 std::shared_ptr<const model::TorsoModel> torso,
                                                 LoopshapedPolicyAdapterSettings settings)
    : realization_(std::move(inverseShaping)),
      torso_(std::move(torso)),
      settings_(settings),
      executor_(State::kAugmentedStateDim, State::kAugmentedInputDim, settings.executor) {
  const auto& r = realization_;
  if (r.A.size() != kNu || r.B.size() != kNu || r.C.size() != kNu || r.D.size() != kNu) {
    throw std::invalid_argument(
        "LoopshapedPolicyAdapter: realization needs 24 entries in A, B, C and D (one filter per "
        "input [lambda; qd_j])");
  }
  for (int i = 0; i < kNu; ++i) {
    if (!(std::abs(r.D[i]) > 0.0) || !std::isfinite(r.A[i]) || !std::isfinite(r.B[i]) ||
        !std::isfinite(r.C[i]) || !std::isfinite(r.D[i])) {
      throw std::invalid_argument("LoopshapedPolicyAdapter: realization entry " +
                                  std::to_string(i) +
                                  " must be finite with D != 0 (inverse pattern, b1 != 0)");
    }
  }
  if (!torso_) {
    throw std::invalid_argument("LoopshapedPolicyAdapter: torso model is null");
  }
  if (!(settings_.controlPeriod > 0.0)) {
    throw std::invalid_argument("LoopshapedPolicyAdapter: controlPeriod must be > 0");
  }
  augmentedState_.setZero(State::kAugmentedStateDim);
  auxiliaryInput_.setZero(State::kAugmentedInputDim);
  nextNominalState_.setZero(State::kAugmentedStateDim);
  nextNominalInput_.setZero(State::kAugmentedInputDim);
}

ExecutionStatus LoopshapedPolicyAdapter::update(const std::shared_ptr<const ocs2::Policy>& policy,
                                                double t, const wbc::Vector18d& q,
                                                const wbc::Vector18d& v,
                                                const std::array<bool, 4>& wbcContacts,
                                                const std::array<bool, 4>& zeroForceFeet,
                                                const wbc::Vector18d& disturbance) {
  const auto& r = realization_;
  toSwitchedModelState(q, v, augmentedState_.head<kNx>());
  augmentedState_.tail<kNu>() = filterState_;
  const ExecutionStatus status = executor_.execute(policy, t, augmentedState_);
  if (status != ExecutionStatus::kPolicy) {
    return status;
  }
  auxiliaryInput_ = executor_.input();
  // 6.6.1: a foot that should push but has no contact executes zero force; its filter output
  // C s + D nu = 0 fixes nu.
  for (int foot = 0; foot < 4; ++foot) {
    if (!zeroForceFeet[static_cast<size_t>(foot)]) {
      continue;
    }
    for (int k = State::kForces + 3 * foot; k < State::kForces + 3 * foot + 3; ++k) {
      auxiliaryInput_[k] = -r.C[k] * filterState_[k] / r.D[k];
    }
  }
  // (6.9): u = C_s s + D_s nu (diagonal realization).
  executedInput_ = r.C.cwiseProduct(filterState_) + r.D.cwiseProduct(auxiliaryInput_);
  const Eigen::VectorXd& nominalState = executor_.nominalState();
  const Eigen::VectorXd& nominalInput = executor_.nominalInput();
  plannedState_ = nominalState.head<kNx>();
  plannedInput_ = r.C.cwiseProduct(nominalState.tail<kNu>()) + r.D.cwiseProduct(nominalInput);

  // Feed-forward qdd_j from the planned joint velocities one period ahead (thesis 6.6).
  const double tNext = std::min(t + settings_.controlPeriod, policy->finalTime());
  policy->nominal(tNext, nextNominalState_, nextNominalInput_);
  motion_.jointAccelerations.setZero();
  if (tNext > t) {
    const int j = State::kJointVelocities;
    const wbc::Vector12d velocityNext =
        r.C.segment<12>(j).cwiseProduct(nextNominalState_.segment<12>(kNx + j)) +
        r.D.segment<12>(j).cwiseProduct(nextNominalInput_.segment<12>(j));
    motion_.jointAccelerations =
        jointAccelerationFeedForward(plannedInput_.segment<12>(j), velocityNext, tNext - t);
  }
  motion_.contacts = wbcContacts;
  for (int foot = 0; foot < 4; ++foot) {
    if (zeroForceFeet[static_cast<size_t>(foot)]) {
      motion_.contacts[static_cast<size_t>(foot)] = false;
    }
  }
  motion_.contactForces = executedInput_.segment<12>(State::kForces);
  motion_.jointVelocities = executedInput_.segment<12>(State::kJointVelocities);
  motion_.plannedJointPositions = plannedState_.segment<12>(State::kJoints);
  reference_ = makeWbcReference(*torso_, q, v, motion_, disturbance);

  // Advance s over one period: zero-order hold of nu, or the zero-output closed loop
  // s' = (A - B C / D) s for zero-force feet.
  const double dt = settings_.controlPeriod;
  for (int k = 0; k < kNu; ++k) {
    const int foot = (k - State::kForces) / 3;
    const bool zeroForce = k < State::kForces + 12 && zeroForceFeet[static_cast<size_t>(foot)];
    double transition = 0.0, inputFactor = 0.0;
    if (zeroForce) {
      zeroOrderHold(r.A[k] - r.B[k] * r.C[k] / r.D[k], dt, transition, inputFactor);
      filterState_[k] = transition * filterState_[k];
    } else {
      zeroOrderHold(r.A[k], dt, transition, inputFactor);
      filterState_[k] = transition * filterState_[k] + inputFactor * r.B[k] * auxiliaryInput_[k];
    }
  }
  return status;
}

}  // namespace pmpc::control
