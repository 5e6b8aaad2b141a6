#include "scenario/controller_factory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scenario/stand_scenario_controller.h"

namespace pmpc::scenario {

bool locomotionControllerAvailable() {
#ifdef PMPC_SCENARIO_HAS_LOCOMOTION_CONTROLLER
  return true;
#else
  return false;
#endif
}

ControllerFactory controllerFactory(const std::string& kind,
                                    const LocomotionControllerOptions& options) {
  if (kind == "stand") {
    return [](const sim::RobotSetup& robot, const sim::SimSettings& settings) {
      return std::unique_ptr<ScenarioController>(
          std::make_unique<StandScenarioController>(sim::StandController(
              robot.description.nominalJointAngles, settings.standKp, settings.standKd)));
    };
  }
  if (kind == "mpc") {
    static_cast<void>(options);  // unused while the MPC controller is not built in
    if (!locomotionControllerAvailable()) {
      throw std::runtime_error(
          "the MPC + WBC scenario controller is not built (src/tools/scenario/"
          "locomotion_scenario_controller.cpp is missing); use --controller stand");
    }
#ifdef PMPC_SCENARIO_HAS_LOCOMOTION_CONTROLLER
    return [options](const sim::RobotSetup& robot, const sim::SimSettings& settings) {
      static_cast<void>(robot);
      LocomotionControllerOptions withPeriod = options;
      withPeriod.controlPeriod = settings.sim.controlPeriod;
      // The loop calls updateMpc every whole number of ticks (scenario_loop.cpp).
      withPeriod.mpcPeriod =
          std::max(1L, std::lround(options.mpcPeriod / withPeriod.controlPeriod)) *
          withPeriod.controlPeriod;
      return makeLocomotionScenarioController(withPeriod);
    };
#endif
  }
  throw std::invalid_argument("--controller must be stand or mpc, got '" + kind + "'");
}

}  // namespace pmpc::scenario
