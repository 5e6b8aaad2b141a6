#pragma once

#include <array>
#include <memory>

#include "ocs2_core/loopshaping/loopshaping.h"
#include "ocs2_core/policy/policy.h"
#include "perceptive_mpc/control/policy_executor.h"
#include "perceptive_mpc/control/wbc_reference_builder.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::control {

struct LoopshapedPolicyAdapterSettings {
  double controlPeriod = 1.0 / 400.0;  ///< [s] tick of the execution loop (thesis 6.6: 400 Hz)
  PolicyExecutorSettings executor;
};

/// Turns the MPC policy of the loopshaped switched model (48 states X = [x; s], 24 auxiliary
/// inputs nu, thesis (6.9)-(6.11), inverse pattern) into the WBC reference at the control rate:
///   1. X = [x measured; s], with s the filter state the robot side integrates itself,
///   2. nu = nu*(t) + K(t) (X - X*(t))                     (PolicyExecutor, ch. 3),
///   3. executed u = [lambda; qd_j] = C_s s + D_s nu        (6.9, diagonal realization),
///   4. ExecutedMotion -> makeWbcReference (torso acceleration of (6.8)),
///   5. s advanced over one control period with the executed nu (zero-order hold, exact for the
///      diagonal filter).
/// Feet listed as zero-force (contact event kRegainContact, 6.6.1) execute lambda = 0 and their
/// force filter states follow the filter under zero output: nu = -C s / D, i.e.
/// s' = (A - B C / D) s, integrated exactly over the period. The regaining motion itself
/// (applyRegainMotion, needs forward kinematics) stays with the caller.
/// On an absent or stale policy nothing is changed (s is held) and the caller applies
/// stanceHoldReference. Allocation-free after construction. The torso model must outlive the
/// adapter only through the shared pointer.
class LoopshapedPolicyAdapter {
 public:
  using Vector24d = locomotion::Vector24d;

  /// `inverseShaping`: (A_s, B_s, C_s, D_s) of s = r^-1 (ocs2::realizeInverseShaping), 24
  /// entries each, D_s without zeros. Throws std::invalid_argument otherwise.
  LoopshapedPolicyAdapter(ocs2::FilterRealization inverseShaping,
                          std::shared_ptr<const model::TorsoModel> torso,
                          LoopshapedPolicyAdapterSettings settings = {});

  /// Filter state of the executed system, e.g. from the MPC's initial augmented state.
  void resetFilterState(const Vector24d& filterState) { filterState_ = filterState; }

  /// One control tick at time t with the measured pmpc_model state (q = [p; euler; q_j],
  /// v = [v_lin; omega (base frame); qd_j]). `wbcContacts` and `zeroForceFeet` come from
  /// evaluateContactEvents. On kPolicy, executedInput(), plannedState(), plannedInput(),
  /// motion() and reference() hold the tick's result and the filter state has advanced.
  ExecutionStatus update(const std::shared_ptr<const ocs2::Policy>& policy, double t,
                         const wbc::Vector18d& q, const wbc::Vector18d& v,
                         const std::array<bool, 4>& wbcContacts,
                         const std::array<bool, 4>& zeroForceFeet,
                         const wbc::Vector18d& disturbance);

  /// X fed to the policy: [x measured (switched-model layout); s before the tick].
  const Eigen::VectorXd& augmentedState() const { return augmentedState_; }
  /// Executed nu after the zero-force substitution.
  const Eigen::VectorXd& auxiliaryInput() const { return auxiliaryInput_; }
  const Vector24d& executedInput() const { return executedInput_; }  ///< [lambda; qd_j]
  const Vector24d& plannedState() const { return plannedState_; }    ///< x*(t) (24)
  const Vector24d& plannedInput() const { return plannedInput_; }    ///< C_s s* + D_s nu*
  const Vector24d& filterState() const { return filterState_; }      ///< s after the tick
  const ExecutedMotion& motion() const { return motion_; }
  const wbc::WbcReference& reference() const { return reference_; }
  const PolicyExecutor& executor() const { return executor_; }
  const ocs2::FilterRealization& realization() const { return realization_; }

 private:
  ocs2::FilterRealization realization_;
  std::shared_ptr<const model::TorsoModel> torso_;
  LoopshapedPolicyAdapterSettings settings_;
  PolicyExecutor executor_;
  Eigen::VectorXd augmentedState_, auxiliaryInput_, nextNominalState_, nextNominalInput_;
  Vector24d executedInput_ = Vector24d::Zero();
  Vector24d plannedState_ = Vector24d::Zero();
  Vector24d plannedInput_ = Vector24d::Zero();
  Vector24d filterState_ = Vector24d::Zero();
  ExecutedMotion motion_;
  wbc::WbcReference reference_;
};

/// Switched-model state x (24, thesis order [euler; p; omega_B; v_B; q_j]) from pmpc_model
/// q = [p; euler; q_j], v = [v_lin; omega; qd_j] (base frame), the inverse of
/// locomotion::toModelConfiguration / toModelVelocity.
void toSwitchedModelState(const wbc::Vector18d& q, const wbc::Vector18d& v,
                          Eigen::Ref<Eigen::VectorXd> x);

}  // namespace pmpc::control
