#pragma once

#include <string>

#include "scenario/scenario_controller.h"
#include "scenario/scenario_loop.h"

namespace pmpc::scenario {

/// True when LOOP-CTRL's MPC + WBC controller (locomotion_scenario_controller.cpp) is built in.
bool locomotionControllerAvailable();

/// "stand": the joint-PD stand controller with sim.yaml's gains. "mpc": the MPC + WBC controller
/// with `options` (std::runtime_error when it is not built in). Other kinds: invalid_argument.
ControllerFactory controllerFactory(const std::string& kind,
                                    const LocomotionControllerOptions& options);

}  // namespace pmpc::scenario
