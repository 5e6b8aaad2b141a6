#include "scenario/scenario_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "perceptive_mpc/model/kinematics.h"

namespace pmpc::scenario {

Eigen::Vector2d rollPitch(const Eigen::Matrix3d& worldFromBase) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): third row = (-sin p, cos p sin r, cos p cos r).
  const double pitch = std::asin(std::clamp(-worldFromBase(2, 0), -1.0, 1.0));
  const double roll = std::atan2(worldFromBase(2, 1), worldFromBase(2, 2));
  return {roll, pitch};
}

std::string fallReason(const Eigen::Vector3d& basePosition, const Eigen::Matrix3d& baseRotation,
                       const GroundTruthTerrain& terrain, const FallCriteria& criteria) {
  const Eigen::Vector2d angles = rollPitch(baseRotation);
  if (std::abs(angles.x()) > criteria.maxTilt || std::abs(angles.y()) > criteria.maxTilt) {
    return "tilt";
  }
  const double ground =
      terrain.highestSurfaceNear(basePosition.x(), basePosition.y(), criteria.clearanceWindow);
  if (std::isfinite(ground) && basePosition.z() - ground < criteria.minBaseClearance) {
    return "base_height";
  }
  return "";
}

namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double lengthSquared = ab.squaredNorm();
  const double s =
      lengthSquared > 0.0 ? std::clamp((p - a).dot(ab) / lengthSquared, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

}  // namespace

double distanceToConvexPolygon(const perception::Polygon2d& polygon, const Eigen::Vector2d& point) {
  if (polygon.empty()) {
    throw std::invalid_argument("distanceToConvexPolygon: empty polygon");
  }
  const std::size_t n = polygon.size();
  if (n >= 3) {
    bool inside = true;
    for (std::size_t i = 0; i < n && inside; ++i) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[(i + 1) % n];
      inside = cross(b - a, point - a) >= 0.0;
    }
    if (inside) {
      return 0.0;
    }
  }
  double distance = (point - polygon[0]).norm();
  const std::size_t edges = n >= 3 ? n : n - 1;  // closed ring; a 2-gon is one segment
  for (std::size_t i = 0; i < edges; ++i) {
    distance = std::min(distance, distanceToSegment(point, polygon[i], polygon[(i + 1) % n]));
  }
  return distance;
}

std::vector<PlannedStance> plannedStancesAt(const locomotion::FootReferences& plan, double t) {
  std::vector<PlannedStance> stances;
  for (int leg = 0; leg < 4; ++leg) {
    if (plan.legs[static_cast<std::size_t>(leg)].empty()) {
      continue;
    }
    const locomotion::FootPhase& phase = plan.phaseAt(leg, t);
    if (!phase.contact || t < phase.start) {
      continue;  // in swing, or before the plan's first phase
    }
    PlannedStance stance;
    stance.leg = leg;
    stance.touchdownTime = phase.start;
    stance.liftoffTime = phase.end;
    stance.foothold = phase.touchdown;
    stance.halfSpaceA = phase.halfSpaceA;
    stance.halfSpaceB = phase.halfSpaceB;
    stances.push_back(std::move(stance));
  }
  return stances;
}

double distanceToPlannedPolygon(const PlannedStance& stance, const Eigen::Vector3d& contactPoint) {
  if (stance.polygon.empty()) {
    if (stance.halfSpaceA.rows() == 0 || stance.halfSpaceB.size() != stance.halfSpaceA.rows()) {
      return 0.0;  // no region planned (or a malformed one: nothing to check against)
    }
    double distance = 0.0;
    for (Eigen::Index i = 0; i < stance.halfSpaceA.rows(); ++i) {
      const double norm = stance.halfSpaceA.row(i).norm();
      if (norm > 0.0) {
        const double h = stance.halfSpaceA.row(i).dot(contactPoint) + stance.halfSpaceB[i];
        distance = std::max(distance, -h / norm);
      }
    }
    return distance;
  }
  const Eigen::Vector3d inPlane = stance.planeToWorld.inverse() * contactPoint;
  return distanceToConvexPolygon(stance.polygon, inPlane.head<2>());
}

double maxSpherePenetration(const std::vector<Eigen::Vector3d>& centers, double radius,
                            const GroundTruthTerrain& terrain) {
  double deepest = 0.0;
  for (const Eigen::Vector3d& center : centers) {
    deepest = std::max(deepest, radius - terrain.signedDistance(center));
  }
  return deepest;
}

KneeSpheres::KneeSpheres(const model::Model& model, const std::vector<std::string>& kneeFrames)
    : model_(model), data_(model) {
  for (const std::string& name : kneeFrames) {
    frames_.push_back(model.frameIndex(name));
  }
  centers_.resize(frames_.size());
}

const std::vector<Eigen::Vector3d>& KneeSpheres::centers(const Eigen::VectorXd& q) {
  model::forwardKinematics(model_, data_, q);
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    centers_[i] = model::framePlacement(model_, data_, frames_[i]).translation;
  }
  return centers_;
}

StepTracker::StepTracker(const Settings& settings) : settings_(settings) {
  if (settings.touchdownTicks < 1 || settings.liftoffTicks < 1 ||
      !(settings.faceHeightTolerance >= 0.0) || !(settings.polygonTolerance >= 0.0)) {
    throw std::invalid_argument(
        "StepTracker: touchdown/lift-off ticks must be >= 1 and tolerances >= 0");
  }
}

void StepTracker::reset(const sim::Observation& observation) {
  for (std::size_t leg = 0; leg < 4; ++leg) {
    const bool contact = observation.feet[leg].inContact;
    inStance_[leg] = contact;
    contactTicks_[leg] = contact ? settings_.touchdownTicks : 0;
    noContactTicks_[leg] = contact ? 0 : settings_.liftoffTicks;
    stepFlagged_[leg] = false;
  }
  steps_ = 0;
  missteps_.clear();
}

void StepTracker::update(const sim::Observation& observation,
                         const std::vector<PlannedStance>& planned,
                         const GroundTruthTerrain& terrain) {
  for (std::size_t leg = 0; leg < 4; ++leg) {
    const sim::FootContact& foot = observation.feet[leg];
    if (foot.inContact) {
      ++contactTicks_[leg];
      noContactTicks_[leg] = 0;
    } else {
      ++noContactTicks_[leg];
      contactTicks_[leg] = 0;
    }
    if (inStance_[leg] && noContactTicks_[leg] >= settings_.liftoffTicks) {
      inStance_[leg] = false;
    }
    if (!inStance_[leg] && contactTicks_[leg] >= settings_.touchdownTicks) {
      inStance_[leg] = true;
      stepFlagged_[leg] = false;
      ++steps_;
    }
    if (!inStance_[leg] || !foot.inContact || stepFlagged_[leg]) {
      continue;
    }
    Misstep misstep;
    if (!terrain.onSteppableFace(foot.position, settings_.faceHeightTolerance)) {
      misstep.reason = "not_on_steppable_face";
    } else {
      for (const PlannedStance& stance : planned) {
        if (stance.leg == static_cast<int>(leg)) {
          const double distance = distanceToPlannedPolygon(stance, foot.position);
          if (distance > settings_.polygonTolerance) {
            misstep.reason = "off_planned_polygon";
            misstep.polygonDistance = distance;
          }
          break;
        }
      }
    }
    if (!misstep.reason.empty()) {
      misstep.time = observation.time;
      misstep.leg = static_cast<int>(leg);
      misstep.contactPoint = foot.position;
      missteps_.push_back(misstep);
      stepFlagged_[leg] = true;
    }
  }
}

}  // namespace pmpc::scenario
