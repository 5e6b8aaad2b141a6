#pragma once

#include <atomic>
#include <memory>

#include "ocs2_core/dynamics/system_dynamics.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"
#include "perceptive_mpc/model/torso_dynamics.h"

namespace pmpc::locomotion {

enum class TorsoModelType {
  ConfigurationDependent,  ///< (6.8): composite inertia M_B(q_j), n_B(q, v) of the full robot
  SingleRigidBody,         ///< inertia frozen at the nominal stance (section 6.4.2 / 6.7.2.2)
};

/// The switched model (6.11) before loopshaping, in the variables of switched_model_state.h:
///   d/dt [theta; p; omega; v; q_j] = [T(theta) omega; R(theta) v; f_B(q, qdot, 0, lambda,
///   tau_dist); q_j_dot]
/// with u = [lambda; q_j_dot]. The mode does not enter the flow: forces of swing legs are held at
/// zero by the equality (6.25). The disturbance wrench tau_dist ([force; torque] at the base
/// origin, base axes) is a parameter, constant over the horizon (setDisturbance between solves).
/// Wrapped by ocs2::makeLoopshapingProblem (inverse pattern, 4s/(s+100) and 3s/(s+50)) this
/// becomes the 48-state / 24-input system of (6.10).
class SwitchedModelDynamics : public ocs2::SystemDynamics {
 public:
  SwitchedModelDynamics(std::shared_ptr<const model::TorsoModel> torso, TorsoModelType type);

  int stateDim() const override { return SwitchedModelState::kStateDim; }
  int inputDim() const override { return SwitchedModelState::kInputDim; }
  void flowMap(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
               ocs2::vector_t& dxdt) const override;
  void flowMapLinearization(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                            const ocs2::vector_t& u,
                            ocs2::VectorFunctionLinearApproximation& out) const override;

  /// Sets tau_dist; call between solves (not while a solve runs).
  void setDisturbance(const model::Vector6d& wrench) { disturbance_ = wrench; }
  const model::Vector6d& disturbance() const { return disturbance_; }
  TorsoModelType type() const { return type_; }
  const model::TorsoModel& torso() const { return *torso_; }

 private:
  std::shared_ptr<const model::TorsoModel> torso_;
  TorsoModelType type_;
  model::Vector6d disturbance_ = model::Vector6d::Zero();
};

}  // namespace pmpc::locomotion
