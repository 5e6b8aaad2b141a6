#include "perceptive_mpc/locomotion/collision_constraint.h"

#include <algorithm>

#include <Eigen/Geometry>

#include "perceptive_mpc/locomotion/foot_kinematics.h"
#include "perceptive_mpc/locomotion/instance_scratch.h"
#include "perceptive_mpc/locomotion/switched_model_state.h"

namespace pmpc::locomotion {

using S = SwitchedModelState;

namespace {
/// Share of the swing reference's own clearance that the mid-swing margin may take (above).
constexpr double kReferenceClearanceShare = 0.5;

const perception::SignedDistanceField* sdfOf(const ReferenceHolder* holder) {
  if (!holder || !holder->feet || !holder->feet->terrain || holder->feet->terrain->sdf.empty())
    return nullptr;
  return &holder->feet->terrain->sdf;
}
}  // namespace

CollisionConstraint::CollisionConstraint(std::shared_ptr<const LocomotionModel> robot,
                                         std::shared_ptr<const ReferenceHolder> references,
                                         CollisionSettings settings)
    : robot_(std::move(robot)), references_(std::move(references)), settings_(settings) {}

int CollisionConstraint::numConstraints(const ocs2::StageInfo& info) const {
  if (!sdfOf(references_.get()))
    return 0;
  return kNumLegs + (settings_.swingFeet ? kNumLegs - numContacts(info.mode) : 0);
}

double CollisionConstraint::swingFootRelaxation(const FootPhase& phase, double t) const {
  const double s =
      std::clamp((t - phase.start) / std::max(phase.end - phase.start, 1e-6), 0.0, 1.0);
  // Mid-swing margin, but never more than half the clearance of the swing reference itself:
  // the bare bump 4 m s (1 - s) rises at 4 m / T (0.46 m/s for a 0.35 s trot swing), faster than
  // the 0.2 m/s lift-off (and 0.4 m/s touch-down) of the reference, so the reference foot came
  // within 3.7 mm of the required distance right after lift-off: below delta (5 mm), on the
  // quadratic branch of the barrier at every lift-off, and violated by any centimetre of
  // tracking error, on a direction the swing equality (6.25 ff.) pins.
  double bump = settings_.midSwingMargin * 4.0 * s * (1.0 - s);
  const perception::SignedDistanceField* sdf = sdfOf(references_.get());
  if (sdf != nullptr && !phase.contact) {
    const double referenceClearance = sdf->value(phase.swing.position(t)) - settings_.footRadius;
    bump = std::min(bump, kReferenceClearanceShare * std::max(0.0, referenceClearance));
  }
  // A foot lifting off closer to the map than its sphere radius (perceived terrain above the
  // real one) starts relaxed by that much and is guided out along a cubic (6.23).
  const double belowMap = std::min(0.0, phase.liftoffClearance - settings_.footRadius);
  return bump + belowMap * (1.0 - 3.0 * s * s + 2.0 * s * s * s);
}

void CollisionConstraint::value(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                const ocs2::vector_t& u, ocs2::vector_t& c) const {
  // Row counts change with the mode: one scratch per count (no reallocation between nodes).
  auto& scratch =
      instanceScratch<ocs2::VectorFunctionLinearApproximation>(this, numConstraints(info));
  evaluate(info, x, u, scratch, false);
  c = scratch.f;
}

void CollisionConstraint::linearization(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                        const ocs2::vector_t& u,
                                        ocs2::VectorFunctionLinearApproximation& out) const {
  evaluate(info, x, u, out, true);
}

void CollisionConstraint::evaluate(const ocs2::StageInfo& info, const ocs2::vector_t& x,
                                   const ocs2::vector_t& u,
                                   ocs2::VectorFunctionLinearApproximation& out,
                                   bool derivatives) const {
  const int n = numConstraints(info);
  if (derivatives) {
    out.setZero(n, S::kStateDim, S::kInputDim);
  } else {
    out.f.setZero(n);
  }
  if (n == 0)
    return;
  const perception::SignedDistanceField& sdf = *sdfOf(references_.get());
  const FootReferences& feet = *references_->feet;
  const model::Model& m = *robot_->model;
  KinematicsScratch& scratch = threadScratch(m);
  updateKinematics(m, x, u, scratch);
  Eigen::Vector3d gradient;
  int row = 0;
  auto addSphere = [&](int frame, double required) {
    const FrameKinematics& fk = frameKinematics(m, frame, scratch);
    out.f[row] = sdf.valueAndGradient(fk.position, gradient) - required;
    if (derivatives)
      out.dfdx.row(row) = gradient.transpose() * fk.positionByX;
    ++row;
  };
  for (int l = 0; l < kNumLegs; ++l) {
    const auto li = static_cast<std::size_t>(l);
    addSphere(robot_->kneeFrames[li], settings_.kneeRadius);
    if (settings_.swingFeet && !inContact(info.mode, l)) {
      const FootPhase& phase = feet.phaseAt(l, info.time);
      // At a phase boundary the schedule may already be in contact: no swing relaxation.
      addSphere(
          robot_->footFrames[li],
          settings_.footRadius + (phase.contact ? 0.0 : swingFootRelaxation(phase, info.time)));
    }
  }
}

}  // namespace pmpc::locomotion
