#pragma once

#include <functional>
#include <vector>

#include <memory>

#include "ocs2_core/constraint/constraint_terms.h"
#include "ocs2_core/cost/cost_terms.h"

namespace ocs2 {

/// Perturbed second-order cone of eq. (3.22) on a force F = [Fx, Fy, Fz] in its surface frame:
///   h_eps(F) = mu_c Fz - sqrt(Fx^2 + Fy^2 + eps^2) >= 0.
/// Unlike the plain cone (3.21) it is differentiable at F = 0 (gradient [0, 0, mu_c]), it is
/// infeasible for every Fz <= 0, and it bounds the plain cone from below: h_eps < h, so
/// h_eps >= 0 implies h >= 0 (3.23). Needs eps > 0.
struct PerturbedConeValue {
  scalar_t value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  ///< dh_eps/dF
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();   ///< d2h_eps/dF2 (negative semidefinite)
};
PerturbedConeValue perturbedCone(const Eigen::Vector3d& force, scalar_t frictionCoefficient,
                                 scalar_t epsilon);

/// One row h_eps >= 0 per contact, on forces that are inputs of the problem: contact i reads
/// u.segment<3>(inputIndex_i) (world frame) and rotates it into its surface frame,
/// F_local = R_i' F_world (R_i: columns = surface tangents t1, t2 and normal n in world
/// coordinates). Register it as a soft inequality (relaxed barrier, thesis 3.3.2: friction cone
/// without a polytope approximation). `isActive(info, i)` selects the contacts constrained in a
/// stage (e.g. stance legs of the mode); by default every contact always is.
class PerturbedConeConstraint : public StateInputConstraint {
 public:
  struct Contact {
    int inputIndex = 0;
    Eigen::Matrix3d surfaceRotation = Eigen::Matrix3d::Identity();
  };
  using ActivePredicate = std::function<bool(const StageInfo&, int contact)>;
  PerturbedConeConstraint(std::vector<Contact> contacts, scalar_t frictionCoefficient,
                          scalar_t epsilon, ActivePredicate isActive = nullptr);
  int numConstraints(const StageInfo& info) const override;
  void value(const StageInfo& info, const vector_t& x, const vector_t& u,
             vector_t& c) const override;
  void linearization(const StageInfo& info, const vector_t& x, const vector_t& u,
                     VectorFunctionLinearApproximation& out) const override;
  scalar_t frictionCoefficient() const { return mu_; }
  scalar_t epsilon() const { return epsilon_; }
  const std::vector<Contact>& contacts() const { return contacts_; }
  bool active(const StageInfo& info, int i) const { return !isActive_ || isActive_(info, i); }
  /// R_i' u.segment<3>(inputIndex_i); throws if the contact reads beyond u.
  Eigen::Vector3d localForce(int i, const vector_t& u) const;

 private:
  std::vector<Contact> contacts_;
  scalar_t mu_, epsilon_;
  ActivePredicate isActive_;
};

/// Relaxed barrier (6.18) on the rows of a PerturbedConeConstraint as a stage cost with the
/// exact Hessian sum_i B''(h_i) dh_i dh_i' + B'(h_i) d2h_i. Both parts are p.s.d. (B' < 0
/// everywhere and h_eps is concave), so the exact model is as convex as the Gauss-Newton one
/// of RelaxedBarrierCost (6.32), which drops B' d2h: the dropped part is the tangential
/// curvature that keeps a step inside the cone's round boundary. Without it the SLQ did not
/// converge within 50 iterations on the Fig. 3.5 problem of test_slq_barrier_gains.cpp (31
/// iterations with it).
class PerturbedConeBarrierCost : public StageCost {
 public:
  /// mu > 0 (barrier weight), delta > 0 (relaxation).
  PerturbedConeBarrierCost(std::shared_ptr<const PerturbedConeConstraint> cone, scalar_t mu,
                           scalar_t delta);
  scalar_t value(const StageInfo& info, const vector_t& x, const vector_t& u) const override;
  void addQuadraticApproximation(const StageInfo& info, const vector_t& x, const vector_t& u,
                                 ScalarFunctionQuadraticApproximation& acc) const override;
  const PerturbedConeConstraint& cone() const { return *cone_; }

 private:
  std::shared_ptr<const PerturbedConeConstraint> cone_;
  scalar_t mu_, delta_;
};

}  // namespace ocs2
