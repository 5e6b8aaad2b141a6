#pragma once
// The step and misstep count of `pmpc scenario` (scenario::StepTracker: debounced touch-downs; a
// misstep is a stance off every ground-truth foothold face or > 2 cm off the planned convex
// region, 6.21) for a run outside the scenario harness: controller_node feeds it the measured
// contacts of each tick and its latest plan, so the launch's summary counts what the CLI counts.
// Plain C++ (no ROS).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "perceptive_mpc/locomotion/locomotion_reference.h"
#include "scenario/ground_truth_terrain.h"
#include "scenario/scenario_definition.h"
#include "scenario/scenario_metrics.h"

namespace pmpc::ros_layer {

class ScenarioStepCheck {
 public:
  explicit ScenarioStepCheck(const scenario::ScenarioSpec& spec);

  /// One control tick at time t: measured contact flags and foot positions (world, the sim's
  /// foot frame origins), the latest plan (null before the first). The first call sets the feet
  /// standing at the start (not steps).
  void update(double t, const std::array<bool, 4>& contacts,
              const std::array<Eigen::Vector3d, 4>& feet, const locomotion::FootReferences* plan);

  int steps() const { return tracker_.steps(); }
  int missteps() const { return tracker_.missteps(); }
  const std::vector<scenario::Misstep>& misstepLog() const { return tracker_.misstepLog(); }

 private:
  scenario::GroundTruthTerrain truth_;
  scenario::StepTracker tracker_;
  sim::Observation observation_;
  bool started_ = false;
};

}  // namespace pmpc::ros_layer
