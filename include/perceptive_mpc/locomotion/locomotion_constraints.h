#pragma once

#include <memory>

#include "ocs2_core/constraint/constraint_terms.h"
#include "perceptive_mpc/locomotion/locomotion_reference.h"

namespace pmpc::locomotion {

/// Equalities of section 6.4.7, per leg in leg order: stance -> v_i = 0 (3 rows); swing ->
/// lambda_i = 0 (6.25) (3 rows) and n(t)'(v_i - v_i,ref + k_p (p_i - p_i,ref)) = 0 (1 row).
/// Full row rank in u = [lambda; q_j_dot] away from leg singularities.
class ContactEqualityConstraint : public ocs2::StateInputConstraint {
 public:
  ContactEqualityConstraint(std::shared_ptr<const LocomotionModel> robot,
                            std::shared_ptr<const ReferenceHolder> references, double kp = 3.0);
  int numConstraints(const ocs2::StageInfo& info) const override;
  void value(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
             ocs2::vector_t& c) const override;
  void linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                     ocs2::VectorFunctionLinearApproximation& out) const override;

 private:
  void evaluate(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                ocs2::VectorFunctionLinearApproximation& out, bool derivatives) const;
  std::shared_ptr<const LocomotionModel> robot_;
  std::shared_ptr<const ReferenceHolder> references_;
  double kp_;
};

/// Friction cone (6.22) of every stance foot, h = mu F_z - sqrt(F_x^2 + F_y^2 + eps^2) with
/// F = R_T' lambda in the terrain frame of the foothold (normal from the FootReferences).
class FrictionConeConstraint : public ocs2::StateInputConstraint {
 public:
  FrictionConeConstraint(std::shared_ptr<const ReferenceHolder> references, double mu = 0.7,
                         double epsilon = 5.0);
  int numConstraints(const ocs2::StageInfo& info) const override;
  void value(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
             ocs2::vector_t& c) const override;
  void linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                     ocs2::VectorFunctionLinearApproximation& out) const override;

 private:
  std::shared_ptr<const ReferenceHolder> references_;
  double mu_, epsilon_;
};

/// Foothold half-spaces (6.21) h = A p_i + b >= 0 for stance feet whose phase has a region
/// (the number of rows depends on the references of the current update, not on (x, u)).
class FootholdConstraint : public ocs2::StateInputConstraint {
 public:
  FootholdConstraint(std::shared_ptr<const LocomotionModel> robot,
                     std::shared_ptr<const ReferenceHolder> references);
  int numConstraints(const ocs2::StageInfo& info) const override;
  void value(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
             ocs2::vector_t& c) const override;
  void linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                     ocs2::VectorFunctionLinearApproximation& out) const override;

 private:
  std::shared_ptr<const LocomotionModel> robot_;
  std::shared_ptr<const ReferenceHolder> references_;
};

/// Joint position and velocity limits of (6.20) (12 x 4 rows): upper - q, q - lower,
/// vmax - qdot, qdot + vmax. (Torque rows: see the report, not yet in.)
class JointLimitConstraint : public ocs2::StateInputConstraint {
 public:
  explicit JointLimitConstraint(std::shared_ptr<const LocomotionModel> robot);
  int numConstraints(const ocs2::StageInfo&) const override { return 48; }
  void value(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
             ocs2::vector_t& c) const override;
  void linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                     ocs2::VectorFunctionLinearApproximation& out) const override;

 private:
  Eigen::VectorXd lower_, upper_, velocity_;
};

/// Rotation whose z axis is `normal` (terrain frame; x along the projection of world x).
Eigen::Matrix3d terrainRotation(const Eigen::Vector3d& normal);

}  // namespace pmpc::locomotion
