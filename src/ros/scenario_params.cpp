#include "scenario_params.h"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "node_params.h"
#include "pmpc_sim/terrain_generators.h"

namespace pmpc::ros_layer {

scenario::ScenarioOptions scenarioOptionsFromParams(const ros::NodeHandle& privateNh,
                                                    const std::string& nameParam,
                                                    const std::string& fallback) {
  std::vector<std::string> names = sim::terrainNames();
  names.emplace_back("png");
  scenario::ScenarioOptions options;
  options.name = choiceParam(privateNh, nameParam, fallback, names);
  options.seed = static_cast<std::uint64_t>(intParam(privateNh, "seed", 0, 0, 1 << 30));
  if (options.name == "png") {
    options.terrainPng = stringParam(privateNh, "terrain_png", "");
    if (options.terrainPng.empty()) {
      throw std::invalid_argument(nameParam + " 'png' needs parameter '" +
                                  privateNh.resolveName("terrain_png") + "'");
    }
    options.resolution = doubleParam(privateNh, "terrain_resolution", 0.04, 1e-3, 10.0);
    options.heightScale = doubleParam(privateNh, "terrain_height_scale", 1.0, 1e-6, 100.0);
  }
  return options;
}

}  // namespace pmpc::ros_layer
