#pragma once
// The scenario of `pmpc scenario NAME` named by a node's private parameters (sim_node's scene,
// controller_node's operator), so a launch and the CLI build the same scene and schedule with
// scenario::makeScenario.

#include <string>

#include <ros/node_handle.h>

#include "scenario/scenario_definition.h"

namespace pmpc::ros_layer {

/// Scenario name from the private parameter `nameParam` (default `fallback`: flat, stepping_stones,
/// stairs, gaps, box, obstacle_course or png), `seed`, and for png `terrain_png`,
/// `terrain_resolution`, `terrain_height_scale`. Throws std::invalid_argument naming the
/// parameter.
scenario::ScenarioOptions scenarioOptionsFromParams(const ros::NodeHandle& privateNh,
                                                    const std::string& nameParam,
                                                    const std::string& fallback);

}  // namespace pmpc::ros_layer
