#pragma once
// The metric calculators of `pmpc scenario` (issue 9), each on its own so that tests can feed
// them hand-built cases: fall detection, misstep classification of stance feet against the
// ground-truth footholds and the planned polygons, knee sphere penetration, step counting.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/locomotion/locomotion_reference.h"
#include "perceptive_mpc/model/data.h"
#include "perceptive_mpc/model/model.h"
#include "pmpc_perception/polygon.h"
#include "pmpc_sim/observation.h"
#include "scenario/ground_truth_terrain.h"
#include "scenario/scenario_controller.h"

namespace pmpc::scenario {

/// Fell: the base is closer than `minBaseClearance` above the highest terrain within
/// `clearanceWindow` of it, or |roll| or |pitch| (ZYX Euler angles) exceeds `maxTilt`.
struct FallCriteria {
  double minBaseClearance = 0.2;  ///< [m]; standing ANYmal C: ~0.55 m
  double clearanceWindow = 0.3;   ///< half-width of the square searched for terrain [m]
  double maxTilt = 60.0 * 3.14159265358979323846 / 180.0;  ///< [rad]
};

/// Roll and pitch [rad] of the ZYX Euler angles of `worldFromBase`.
Eigen::Vector2d rollPitch(const Eigen::Matrix3d& worldFromBase);

/// Which fall criterion holds, or "" if none ("base_height" or "tilt").
std::string fallReason(const Eigen::Vector3d& basePosition, const Eigen::Matrix3d& baseRotation,
                       const GroundTruthTerrain& terrain, const FallCriteria& criteria);

/// Euclidean distance [m] from `point` to a convex counter-clockwise polygon; 0 inside or on it.
/// Degenerate polygons (fewer than 3 vertices) measure the distance to their points / segment.
double distanceToConvexPolygon(const perception::Polygon2d& polygon, const Eigen::Vector2d& point);

/// Distance [m], within the plane of `stance`, from the contact point (projected onto that plane)
/// to its polygon, or its half-space violation (see PlannedStance); 0 if it has neither.
double distanceToPlannedPolygon(const PlannedStance& stance, const Eigen::Vector3d& contactPoint);

/// The stances of `plan` the legs stand in at t (the contact phase in progress, with its
/// foothold half-spaces), for StepTracker: the scenario's controller and the ROS controller_node.
std::vector<PlannedStance> plannedStancesAt(const locomotion::FootReferences& plan, double t);

/// Deepest penetration [m] (>= 0) of spheres of `radius` at `centers` into the solid terrain.
double maxSpherePenetration(const std::vector<Eigen::Vector3d>& centers, double radius,
                            const GroundTruthTerrain& terrain);

/// Knee sphere centres (the knee frames' origins, DESIGN.md: r = 0.08 m) at configuration q.
class KneeSpheres {
 public:
  KneeSpheres(const model::Model& model, const std::vector<std::string>& kneeFrames);
  const std::vector<Eigen::Vector3d>& centers(const Eigen::VectorXd& q);

 private:
  const model::Model& model_;
  model::Data data_;
  std::vector<int> frames_;
  std::vector<Eigen::Vector3d> centers_;
};

/// Why a step was a misstep.
struct Misstep {
  double time = 0.0;
  int leg = 0;
  Eigen::Vector3d contactPoint = Eigen::Vector3d::Zero();
  std::string reason;            ///< "not_on_steppable_face" | "off_planned_polygon"
  double polygonDistance = 0.0;  ///< [m], for off_planned_polygon
};

/// Counts steps and missteps from the feet's contact flags. Contacts are debounced: a leg lifts
/// off after `liftoffTicks` ticks without contact and touches down (one step) after
/// `touchdownTicks` ticks in contact. From touchdown to lift-off, every tick the contact point
/// (the foot frame origin) is checked: on a ground-truth foothold face within
/// `faceHeightTolerance`, and within `polygonTolerance` of the planned polygon of the leg's
/// planned stance at that time (if the plan has one). A step counts as at most one misstep.
/// The stances the legs stand in at reset() are checked too but are not steps.
class StepTracker {
 public:
  struct Settings {
    int touchdownTicks = 4;             ///< 10 ms at 400 Hz
    int liftoffTicks = 8;               ///< 20 ms
    double faceHeightTolerance = 0.05;  ///< [m] (sink on soft ground, foot sphere offset)
    double polygonTolerance = 0.02;     ///< [m] (issue 9)
  };

  StepTracker() : StepTracker(Settings{}) {}
  explicit StepTracker(const Settings& settings);
  void reset(const sim::Observation& observation);
  /// One control tick: `planned` are the controller's planned stances at observation.time.
  void update(const sim::Observation& observation, const std::vector<PlannedStance>& planned,
              const GroundTruthTerrain& terrain);

  int steps() const { return steps_; }
  int missteps() const { return static_cast<int>(missteps_.size()); }
  const std::vector<Misstep>& misstepLog() const { return missteps_; }
  /// Debounced stance flags (LF, RF, LH, RH).
  const std::array<bool, 4>& inStance() const { return inStance_; }

 private:
  Settings settings_;
  std::array<bool, 4> inStance_{};
  std::array<int, 4> contactTicks_{};
  std::array<int, 4> noContactTicks_{};
  std::array<bool, 4> stepFlagged_{};
  int steps_ = 0;
  std::vector<Misstep> missteps_;
};

}  // namespace pmpc::scenario
