#pragma once

#include <memory>

#include "ocs2_core/constraint/constraint_terms.h"
#include "perceptive_mpc/locomotion/locomotion_reference.h"

namespace pmpc::locomotion {

struct CollisionSettings {
  double kneeRadius = 0.08;      ///< r_c of the knee spheres [m] (DESIGN.md)
  double footRadius = 0.0;       ///< point feet
  double midSwingMargin = 0.04;  ///< clearance required of a swing foot at mid-swing [m]
  /// Rows for the swing feet too (thesis 6.4.7), not only the knees.
  bool swingFeet = true;
};

/// SDF collision avoidance (6.23), h_c = d_SDF(p_c) - r_c - d_min(t) >= 0, for the 4 knees
/// (always) and the feet in swing, on the SDF of the update's terrain snapshot
/// (FootReferences::terrain; no rows without one).
/// Swing feet: d_min(t) = margin 4 s (1 - s) + min(0, d_0) (1 - 3 s^2 + 2 s^3), s the swing phase:
/// zero at lift-off and touch-down (the foot is on the terrain there), the mid-swing margin in
/// between, and the cubic relaxation of a foot that starts below the map (d_0 = its SDF value at
/// lift-off) back to free space. Rows in leg order: knee, then foot if in swing.
class CollisionConstraint : public ocs2::StateInputConstraint {
 public:
  CollisionConstraint(std::shared_ptr<const LocomotionModel> robot,
                      std::shared_ptr<const ReferenceHolder> references,
                      CollisionSettings settings = {});
  int numConstraints(const ocs2::StageInfo& info) const override;
  void value(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
             ocs2::vector_t& c) const override;
  void linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                     ocs2::VectorFunctionLinearApproximation& out) const override;
  /// d_min(t) of a swing phase (above).
  double swingFootRelaxation(const FootPhase& phase, double t) const;

 private:
  void evaluate(const ocs2::StageInfo& info, const ocs2::vector_t& x, const ocs2::vector_t& u,
                ocs2::VectorFunctionLinearApproximation& out, bool derivatives) const;
  std::shared_ptr<const LocomotionModel> robot_;
  std::shared_ptr<const ReferenceHolder> references_;
  CollisionSettings settings_;
};

}  // namespace pmpc::locomotion
