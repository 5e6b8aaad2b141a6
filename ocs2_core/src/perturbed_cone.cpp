#include "ocs2_core/constraint/perturbed_cone.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ocs2_core/constraint/relaxed_barrier.h"

namespace ocs2 {

PerturbedConeValue perturbedCone(const Eigen::Vector3d& F, scalar_t mu, scalar_t eps) {
  // r = sqrt(Fx^2 + Fy^2 + eps^2) >= eps > 0: smooth everywhere, also at F = 0.
  const scalar_t r = std::sqrt(F.x() * F.x() + F.y() * F.y() + eps * eps);
  PerturbedConeValue out;
  out.value = mu * F.z() - r;
  out.gradient << -F.x() / r, -F.y() / r, mu;
  // d2r/dFt2 = (I r^2 - Ft Ft') / r^3 on the tangential block; h_eps = mu Fz - r.
  const scalar_t r3 = r * r * r;
  out.hessian.setZero();
  out.hessian(0, 0) = -(r * r - F.x() * F.x()) / r3;
  out.hessian(1, 1) = -(r * r - F.y() * F.y()) / r3;
  out.hessian(0, 1) = out.hessian(1, 0) = F.x() * F.y() / r3;
  return out;
}

PerturbedConeConstraint::PerturbedConeConstraint(std::vector<Contact> contacts,
                                                 scalar_t frictionCoefficient, scalar_t epsilon,
                                                 ActivePredicate isActive)
    : contacts_(std::move(contacts)),
      mu_(frictionCoefficient),
      epsilon_(epsilon),
      isActive_(std::move(isActive)) {
  if (!(mu_ > 0.0) || !(epsilon_ > 0.0)) {
    throw std::invalid_argument(
        "PerturbedConeConstraint: need friction coefficient > 0 and "
        "epsilon > 0 (got mu_c = " +
        std::to_string(mu_) + ", eps = " + std::to_string(epsilon_) + ")");
  }
  for (const Contact& c : contacts_) {
    if (c.inputIndex < 0) {
      throw std::invalid_argument("PerturbedConeConstraint: negative input index");
    }
    if (!(c.surfaceRotation.transpose() * c.surfaceRotation).isIdentity(1e-9)) {
      throw std::invalid_argument("PerturbedConeConstraint: surface rotation is not orthonormal");
    }
  }
}

int PerturbedConeConstraint::numConstraints(const StageInfo& info) const {
  int n = 0;
  for (int i = 0; i < static_cast<int>(contacts_.size()); ++i) {
    n += active(info, i) ? 1 : 0;
  }
  return n;
}

Eigen::Vector3d PerturbedConeConstraint::localForce(int i, const vector_t& u) const {
  const Contact& c = contacts_[static_cast<std::size_t>(i)];
  if (c.inputIndex + 3 > u.size()) {
    throw std::invalid_argument("PerturbedConeConstraint: contact " + std::to_string(i) +
                                " reads inputs beyond the input dimension " +
                                std::to_string(u.size()));
  }
  return c.surfaceRotation.transpose() * u.segment<3>(c.inputIndex);
}

void PerturbedConeConstraint::value(const StageInfo& info, const vector_t&, const vector_t& u,
                                    vector_t& c) const {
  c.resize(numConstraints(info));
  int row = 0;
  for (int i = 0; i < static_cast<int>(contacts_.size()); ++i) {
    if (active(info, i)) {
      c[row++] = perturbedCone(localForce(i, u), mu_, epsilon_).value;
    }
  }
}

void PerturbedConeConstraint::linearization(const StageInfo& info, const vector_t& x,
                                            const vector_t& u,
                                            VectorFunctionLinearApproximation& out) const {
  const int n = numConstraints(info);
  out.f.resize(n);
  out.dfdx.setZero(n, x.size());
  out.dfdu.setZero(n, u.size());
  int row = 0;
  for (int i = 0; i < static_cast<int>(contacts_.size()); ++i) {
    if (!active(info, i)) {
      continue;
    }
    const PerturbedConeValue cone = perturbedCone(localForce(i, u), mu_, epsilon_);
    out.f[row] = cone.value;
    // dh/dF_world = dh/dF_local R'  (F_local = R' F_world).
    const Contact& c = contacts_[static_cast<std::size_t>(i)];
    out.dfdu.block<1, 3>(row, c.inputIndex) = (c.surfaceRotation * cone.gradient).transpose();
    ++row;
  }
}

PerturbedConeBarrierCost::PerturbedConeBarrierCost(
    std::shared_ptr<const PerturbedConeConstraint> cone, scalar_t mu, scalar_t delta)
    : cone_(std::move(cone)), mu_(mu), delta_(delta) {
  if (!cone_ || !(mu_ > 0.0) || !(delta_ > 0.0)) {
    throw std::invalid_argument("PerturbedConeBarrierCost: need a cone, mu > 0 and delta > 0");
  }
}

scalar_t PerturbedConeBarrierCost::value(const StageInfo& info, const vector_t&,
                                         const vector_t& u) const {
  const PerturbedConeConstraint& c = *cone_;
  scalar_t sum = 0.0;
  for (int i = 0; i < static_cast<int>(c.contacts().size()); ++i) {
    if (c.active(info, i)) {
      const scalar_t h =
          perturbedCone(c.localForce(i, u), c.frictionCoefficient(), c.epsilon()).value;
      sum += relaxedBarrier(h, mu_, delta_).value;
    }
  }
  return sum;
}

void PerturbedConeBarrierCost::addQuadraticApproximation(
    const StageInfo& info, const vector_t&, const vector_t& u,
    ScalarFunctionQuadraticApproximation& acc) const {
  const PerturbedConeConstraint& c = *cone_;
  for (int i = 0; i < static_cast<int>(c.contacts().size()); ++i) {
    if (!c.active(info, i)) {
      continue;
    }
    const PerturbedConeConstraint::Contact& contact = c.contacts()[static_cast<std::size_t>(i)];
    const PerturbedConeValue h =
        perturbedCone(c.localForce(i, u), c.frictionCoefficient(), c.epsilon());
    const PenaltyDerivatives b = relaxedBarrier(h.value, mu_, delta_);
    // World frame: dh/dF = R dh_local, d2h/dF2 = R d2h_local R'.
    const Eigen::Matrix3d& R = contact.surfaceRotation;
    const Eigen::Vector3d g = R * h.gradient;
    const Eigen::Matrix3d H =
        b.second * g * g.transpose() + b.first * (R * h.hessian * R.transpose());
    const int j = contact.inputIndex;
    acc.f += b.value;
    acc.dfdu.segment<3>(j) += b.first * g;
    acc.dfduu.block<3, 3>(j, j) += H;
  }
}

}  // namespace ocs2
