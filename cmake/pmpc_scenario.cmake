# pmpc_scenario: the deterministic lockstep scenario harness of `pmpc scenario NAME` (issue 9):
# ODE sim + perception from the simulated depth sensors + a ScenarioController (MPC + WBC of
# pmpc_control, or the joint-PD stand controller), metrics and pass criteria. No ROS.
# Headers live next to the sources (src/tools/scenario), included as "scenario/...".
if(TARGET pmpc_sim AND TARGET pmpc_perception AND TARGET pmpc_locomotion)
  set(PMPC_SCENARIO_SOURCES
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/stand_scenario_controller.cpp
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/ground_truth_terrain.cpp
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/scenario_metrics.cpp
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/perception_loop.cpp
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/scenario_definition.cpp
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/scenario_loop.cpp
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/controller_factory.cpp)
  pmpc_add_library(pmpc_scenario
    SOURCES ${PMPC_SCENARIO_SOURCES}
    INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/tools>
    PUBLIC_LIBS pmpc_sim pmpc_perception pmpc_locomotion nlohmann_json::nlohmann_json
    PRIVATE_LIBS pmpc_config)

  # LOOP-CTRL's adapter to pmpc_control's LocomotionController, once it exists. Its presence is
  # also what turns the walking integration tests on (PMPC_SCENARIO_HAS_LOCOMOTION_CONTROLLER).
  set(PMPC_SCENARIO_LOCOMOTION_CONTROLLER
      ${PROJECT_SOURCE_DIR}/src/tools/scenario/locomotion_scenario_controller.cpp)
  if(EXISTS ${PMPC_SCENARIO_LOCOMOTION_CONTROLLER} AND TARGET pmpc_control)
    target_sources(pmpc_scenario PRIVATE ${PMPC_SCENARIO_LOCOMOTION_CONTROLLER})
    target_link_libraries(pmpc_scenario PUBLIC pmpc_control)
    target_compile_definitions(pmpc_scenario PUBLIC PMPC_SCENARIO_HAS_LOCOMOTION_CONTROLLER=1)
  endif()

  # `pmpc scenario NAME` (also `pmpc scenario stand`, which used to be cmd_scenario_stand.cpp).
  list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_scenario.cpp)
  list(APPEND PMPC_CLI_LIBRARIES pmpc_scenario)

  # Metric calculators vs hand-built cases, the loop with the stand controller (determinism,
  # perception at 20 Hz, the start platform under the robot), foothold selection on stones.
  # Walking tests: test_scenario_walking (skipped without the controller).
  pmpc_add_gtest(test_scenario
    SOURCES test/scenario/test_scenario_metrics.cpp test/scenario/test_scenario_loop.cpp
            test/scenario/test_foothold_selection.cpp
    LIBS pmpc_scenario)
  pmpc_add_gtest(test_scenario_walking
    SOURCES test/scenario/test_scenario_walking.cpp
    LIBS pmpc_scenario)
endif()
