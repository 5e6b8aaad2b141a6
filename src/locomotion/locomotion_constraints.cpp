#include "perceptive_mpc/locomotion/locomotion_constraints.h"

#include <cmath>
#include <stdexcept>

#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/instance_scratch.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

Eigen::Matrix3d terrainRotation(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d z = normal.normalized();
  Eigen::Vector3d xAxis = Eigen::Vector3d::UnitX() - z.x() * z;
  if (xAxis.norm() < 1e-6)
    xAxis = Eigen::Vector3d::UnitY() - z.y() * z;
  xAxis.normalize();
  Eigen::Matrix3d R;
  R.col(0) = xAxis;
  R.col(1) = z.cross(xAxis);
  R.col(2) = z;
  return R;
}

namespace {
const FootReferences& feetOf(const std::shared_ptr<const ReferenceHolder>& h, const char* who) {
  if (!h || !h->feet)
    throw std::logic_error(std::string(who) + ": no foot references set");
  return *h->feet;
}
}  // namespace

// ---------------------------------------------------------------- contact equalities
ContactEqualityConstraint::ContactEqualityConstraint(std::shared_ptr<const LocomotionModel> robot,
                                                     std::shared_ptr<const ReferenceHolder> refs,
                                                     double kp)
    : robot_(std::move(robot)), references_(std::move(refs)), kp_(kp) {}

int ContactEqualityConstraint::numConstraints(const ocs2::StageInfo& info) const {
  int n = 0;
  for (int l = 0; l < kNumLegs; ++l)
    n += inContact(info.mode, l) ? 3 : 4;
  return n;
}

void ContactEqualityConstraint::value(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                      const ocs2::vector_t& u, ocs2::vector_t& c) const {
  // Row counts change with the mode: one scratch per count (no reallocation between nodes).
  auto& scratch =
      instanceScratch<ocs2::VectorFunctionLinearApproximation>(this, numConstraints(info));
  evaluate(info, x, u, scratch, false);
  c = scratch.f;
}

void ContactEqualityConstraint::linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                              const ocs2::vector_t& u,
                                              ocs2::VectorFunctionLinearApproximation& out) const {
  evaluate(info, x, u, out, true);
}

void ContactEqualityConstraint::evaluate(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                         const ocs2::vector_t& u,
                                         ocs2::VectorFunctionLinearApproximation& out,
                                         bool derivatives) const {
  const int n = numConstraints(info);
  if (derivatives) {
    out.setZero(n, S::kStateDim, S::kInputDim);
  } else {
    out.f.setZero(n);
  }
  const model::Model& m = *robot_->model;
  KinematicsScratch& scratch = threadScratch(m);
  updateKinematics(m, x, u, scratch);
  int row = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (inContact(info.mode, l)) {
      const FrameKinematics& fk =
          frameKinematics(m, robot_->footFrames[static_cast<std::size_t>(l)], scratch);
      out.f.segment<3>(row) = fk.velocity;
      if (derivatives) {
        out.dfdx.middleRows<3>(row) = fk.velocityByX;
        out.dfdu.middleRows<3>(row) = fk.velocityByU;
      }
      row += 3;
    } else {
      out.f.segment<3>(row) = u.segment<3>(S::kForces + 3 * l);
      if (derivatives)
        out.dfdu.block<3, 3>(row, S::kForces + 3 * l).setIdentity();
      row += 3;
      const FootReferences& feet = feetOf(references_, "ContactEqualityConstraint");
      const FrameKinematics& fk =
          frameKinematics(m, robot_->footFrames[static_cast<std::size_t>(l)], scratch);
      const Eigen::Vector3d nrm = feet.normal(l, info.time);
      out.f[row] = nrm.dot(fk.velocity - feet.velocity(l, info.time) +
                           kp_ * (fk.position - feet.position(l, info.time)));
      if (derivatives) {
        out.dfdx.row(row) = nrm.transpose() * (fk.velocityByX + kp_ * fk.positionByX);
        out.dfdu.row(row) = nrm.transpose() * fk.velocityByU;
      }
      row += 1;
    }
  }
}

// ---------------------------------------------------------------- friction cone
FrictionConeConstraint::FrictionConeConstraint(std::shared_ptr<const ReferenceHolder> refs,
                                               double mu, double epsilon)
    : references_(std::move(refs)), mu_(mu), epsilon_(epsilon) {
  if (!(mu > 0.0) || !(epsilon > 0.0)) {
    throw std::invalid_argument("FrictionConeConstraint: mu and epsilon must be > 0");
  }
}

int FrictionConeConstraint::numConstraints(const ocs2::StageInfo& info) const {
  return numContacts(info.mode);
}

void FrictionConeConstraint::value(const ocs2::StageInfo& info, const ocs2::vector_t&,
                                   const ocs2::vector_t& u, ocs2::vector_t& c) const {
  // Same rows as linearization(), without the Jacobian (no scratch, no allocation).
  c.resize(numConstraints(info));
  const FootReferences* feet = references_ ? references_->feet.get() : nullptr;
  int row = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (!inContact(info.mode, l))
      continue;
    const Eigen::Vector3d nrm = feet ? feet->normal(l, info.time) : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d F = terrainRotation(nrm).transpose() * u.segment<3>(S::kForces + 3 * l);
    c[row++] = mu_ * F.z() - std::sqrt(F.x() * F.x() + F.y() * F.y() + epsilon_ * epsilon_);
  }
}

void FrictionConeConstraint::linearization(const ocs2::StageInfo& info, const ocs2::vector_t&,
                                           const ocs2::vector_t& u,
                                           ocs2::VectorFunctionLinearApproximation& out) const {
  const int n = numConstraints(info);
  out.setZero(n, S::kStateDim, S::kInputDim);
  const FootReferences* feet = references_ ? references_->feet.get() : nullptr;
  int row = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (!inContact(info.mode, l))
      continue;
    const Eigen::Vector3d nrm = feet ? feet->normal(l, info.time) : Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d RT = terrainRotation(nrm);
    const Eigen::Vector3d F = RT.transpose() * u.segment<3>(S::kForces + 3 * l);
    const double root = std::sqrt(F.x() * F.x() + F.y() * F.y() + epsilon_ * epsilon_);
    out.f[row] = mu_ * F.z() - root;
    const Eigen::RowVector3d dhdF(-F.x() / root, -F.y() / root, mu_);
    out.dfdu.block<1, 3>(row, S::kForces + 3 * l) = dhdF * RT.transpose();
    ++row;
  }
}

// ---------------------------------------------------------------- foothold half-spaces
FootholdConstraint::FootholdConstraint(std::shared_ptr<const LocomotionModel> robot,
                                       std::shared_ptr<const ReferenceHolder> refs)
    : robot_(std::move(robot)), references_(std::move(refs)) {}

int FootholdConstraint::numConstraints(const ocs2::StageInfo& info) const {
  const FootReferences* feet = references_ ? references_->feet.get() : nullptr;
  if (!feet)
    return 0;
  int n = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (!inContact(info.mode, l))
      continue;
    // Only a stance phase constrains the foot: at a phase boundary that disagrees with the
    // node's mode, the swing phase carries the NEXT foothold's polygon.
    const FootPhase& phase = feet->phaseAt(l, info.time);
    if (phase.contact)
      n += static_cast<int>(phase.halfSpaceB.size());
  }
  return n;
}

void FootholdConstraint::value(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                               const ocs2::vector_t& u, ocs2::vector_t& c) const {
  // Same rows as linearization(), without the Jacobian (no scratch, no allocation).
  const int n = numConstraints(info);
  c.resize(n);
  if (n == 0)
    return;
  const FootReferences& feet = *references_->feet;
  const model::Model& m = *robot_->model;
  KinematicsScratch& scratch = threadScratch(m);
  updateKinematics(m, x, u, scratch);
  int row = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (!inContact(info.mode, l))
      continue;
    const FootPhase& phase = feet.phaseAt(l, info.time);
    const int k = static_cast<int>(phase.halfSpaceB.size());
    if (k == 0 || !phase.contact)
      continue;
    const FrameKinematics& fk =
        frameKinematics(m, robot_->footFrames[static_cast<std::size_t>(l)], scratch);
    c.segment(row, k).noalias() = phase.halfSpaceA * fk.position;
    c.segment(row, k) += phase.halfSpaceB;
    row += k;
  }
}

void FootholdConstraint::linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                       const ocs2::vector_t& u,
                                       ocs2::VectorFunctionLinearApproximation& out) const {
  const int n = numConstraints(info);
  out.setZero(n, S::kStateDim, S::kInputDim);
  if (n == 0)
    return;
  const FootReferences& feet = *references_->feet;
  const model::Model& m = *robot_->model;
  KinematicsScratch& scratch = threadScratch(m);
  updateKinematics(m, x, u, scratch);
  int row = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (!inContact(info.mode, l))
      continue;
    const FootPhase& phase = feet.phaseAt(l, info.time);
    const int k = static_cast<int>(phase.halfSpaceB.size());
    if (k == 0 || !phase.contact)
      continue;
    const FrameKinematics& fk =
        frameKinematics(m, robot_->footFrames[static_cast<std::size_t>(l)], scratch);
    // noalias: no heap temporary for the dynamic-size products (no allocation per node).
    out.f.segment(row, k).noalias() = phase.halfSpaceA * fk.position;
    out.f.segment(row, k) += phase.halfSpaceB;
    out.dfdx.middleRows(row, k).noalias() = phase.halfSpaceA * fk.positionByX;
    row += k;
  }
}

// ---------------------------------------------------------------- joint limits
JointLimitConstraint::JointLimitConstraint(std::shared_ptr<const LocomotionModel> robot)
    : lower_(12), upper_(12), velocity_(12) {
  for (int j = 0; j < 12; ++j) {
    const auto& lim = robot->model->jointLimits.at(static_cast<std::size_t>(j));
    lower_[j] = lim.lower;
    upper_[j] = lim.upper;
    velocity_[j] = lim.velocity > 0.0 ? lim.velocity : 10.0;
  }
}

void JointLimitConstraint::value(const ocs2::StageInfo&, const ocs2::vector_t& x,
                                 const ocs2::vector_t& u, ocs2::vector_t& c) const {
  c.resize(48);
  const auto q = x.segment<12>(S::kJoints);
  const auto qd = u.segment<12>(S::kJointVelocities);
  c.segment<12>(0) = upper_ - q;
  c.segment<12>(12) = q - lower_;
  c.segment<12>(24) = velocity_ - qd;
  c.segment<12>(36) = qd + velocity_;
}

void JointLimitConstraint::linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                         const ocs2::vector_t& u,
                                         ocs2::VectorFunctionLinearApproximation& out) const {
  out.setZero(48, S::kStateDim, S::kInputDim);
  value(info, x, u, out.f);
  out.dfdx.block<12, 12>(0, S::kJoints) = -Eigen::MatrixXd::Identity(12, 12);
  out.dfdx.block<12, 12>(12, S::kJoints).setIdentity();
  out.dfdu.block<12, 12>(24, S::kJointVelocities) = -Eigen::MatrixXd::Identity(12, 12);
  out.dfdu.block<12, 12>(36, S::kJointVelocities).setIdentity();
}

}  // namespace pmpc::locomotion
