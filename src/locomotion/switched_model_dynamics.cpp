#include "perceptive_mpc/locomotion/switched_model_dynamics.h"

#include <stdexcept>

#include "perceptive_mpc/locomotion/euler_rates.h"
#include "perceptive_mpc/model/euler_zyx.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

namespace {
void checkSizes(const ocs2::vector_t& x, const ocs2::vector_t& u) {
  if (x.size() != S::kStateDim || u.size() != S::kInputDim) {
    throw std::invalid_argument("SwitchedModelDynamics: expected x of size 24 and u of size 24");
  }
}
}  // namespace

SwitchedModelDynamics::SwitchedModelDynamics(std::shared_ptr<const model::TorsoModel> torso,
                                             TorsoModelType type)
    : torso_(std::move(torso)), type_(type) {
  if (!torso_)
    throw std::invalid_argument("SwitchedModelDynamics: null torso model");
}

void SwitchedModelDynamics::flowMap(const ocs2::StageInfo& /*info*/, const ocs2::vector_t& x,
                                    const ocs2::vector_t& u, ocs2::vector_t& dxdt) const {
  checkSizes(x, u);
  const Eigen::Vector3d euler = x.segment<3>(S::kEuler);
  const model::Vector18d q = toModelConfiguration(x);
  const model::Vector18d v = toModelVelocity(x, u);
  const model::Vector12d forces = u.segment<12>(S::kForces);
  const model::Vector6d acc =
      type_ == TorsoModelType::ConfigurationDependent
          ? model::torsoAcceleration(*torso_, q, v, forces, disturbance_)
          : model::singleRigidBodyAcceleration(*torso_, q, v, forces, disturbance_);
  dxdt.resize(S::kStateDim);
  dxdt.segment<3>(S::kEuler) = eulerRatesFromBodyRates(euler) * x.segment<3>(S::kAngularVelocity);
  dxdt.segment<3>(S::kPosition) =
      model::rotationFromEulerZyx(euler) * x.segment<3>(S::kLinearVelocity);
  dxdt.segment<3>(S::kAngularVelocity) = acc.tail<3>();
  dxdt.segment<3>(S::kLinearVelocity) = acc.head<3>();
  dxdt.segment<12>(S::kJoints) = u.segment<12>(S::kJointVelocities);
}

void SwitchedModelDynamics::flowMapLinearization(
    const ocs2::StageInfo& /*info*/, const ocs2::vector_t& x, const ocs2::vector_t& u,
    ocs2::VectorFunctionLinearApproximation& out) const {
  checkSizes(x, u);
  const Eigen::Vector3d euler = x.segment<3>(S::kEuler);
  const Eigen::Vector3d omega = x.segment<3>(S::kAngularVelocity);
  const Eigen::Vector3d vel = x.segment<3>(S::kLinearVelocity);
  const model::Vector18d q = toModelConfiguration(x);
  const model::Vector18d v = toModelVelocity(x, u);
  const model::Vector12d forces = u.segment<12>(S::kForces);
  model::TorsoDynamicsDerivatives d;
  if (type_ == TorsoModelType::ConfigurationDependent) {
    model::torsoDynamicsDerivatives(*torso_, q, v, forces, disturbance_, d);
  } else {
    model::singleRigidBodyDerivatives(*torso_, q, v, forces, disturbance_, d);
  }
  out.setZero(S::kStateDim, S::kStateDim, S::kInputDim);
  const Eigen::Matrix3d T = eulerRatesFromBodyRates(euler);
  const Eigen::Matrix3d R = model::rotationFromEulerZyx(euler);
  out.f.segment<3>(S::kEuler) = T * omega;
  out.f.segment<3>(S::kPosition) = R * vel;
  out.f.segment<3>(S::kAngularVelocity) = d.acceleration.tail<3>();
  out.f.segment<3>(S::kLinearVelocity) = d.acceleration.head<3>();
  out.f.segment<12>(S::kJoints) = u.segment<12>(S::kJointVelocities);

  // Kinematic rows.
  out.dfdx.block<3, 3>(S::kEuler, S::kEuler) = eulerRatesDerivative(euler, omega);
  out.dfdx.block<3, 3>(S::kEuler, S::kAngularVelocity) = T;
  const auto dR = model::rotationDerivativesEulerZyx(euler);
  for (int k = 0; k < 3; ++k)
    out.dfdx.block<3, 1>(S::kPosition, S::kEuler + k) = dR[k] * vel;
  out.dfdx.block<3, 3>(S::kPosition, S::kLinearVelocity) = R;
  out.dfdu.block<12, 12>(S::kJoints, S::kJointVelocities).setIdentity();

  // Torso rows: model order [lin; ang] -> state rows (omega at 6, v at 9).
  for (int half = 0; half < 2; ++half) {
    const int modelRow = half == 0 ? 3 : 0;  // angular first in the state
    const int row = half == 0 ? S::kAngularVelocity : S::kLinearVelocity;
    out.dfdx.block<3, 3>(row, S::kEuler) = d.byEulerAngles.middleRows<3>(modelRow);
    out.dfdx.block<3, 12>(row, S::kJoints) = d.byJointAngles.middleRows<3>(modelRow);
    out.dfdx.block<3, 3>(row, S::kAngularVelocity) = d.byBaseTwist.block<3, 3>(modelRow, 3);
    out.dfdx.block<3, 3>(row, S::kLinearVelocity) = d.byBaseTwist.block<3, 3>(modelRow, 0);
    out.dfdu.block<3, 12>(row, S::kForces) = d.byContactForces.middleRows<3>(modelRow);
    out.dfdu.block<3, 12>(row, S::kJointVelocities) = d.byJointVelocities.middleRows<3>(modelRow);
  }
}

}  // namespace pmpc::locomotion
