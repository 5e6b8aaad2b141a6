# pmpc_scenario: the deterministic lockstep scenario harness of `pmpc scenario NAME` (issue 9):
# ODE sim + perception from the simulated depth sensors + a ScenarioController (MPC + WBC of
# pmpc_control, or the joint-PD stand controller), metrics and pass criteria. No ROS.
# Headers live next to the sources (src/tools/scenario), included as "scenario/...".
if(TARGET pmpc_sim AND TARGET pmpc_perception AND TARGET pmpc_locomotion)
  set(PMPC_SCENARIO_SOURCES
    ${PROJECT_SOURCE_DIR}/src/tools/scenario/stand_scenario_controller.cpp)
  pmpc_add_library(pmpc_scenario
    SOURCES ${PMPC_SCENARIO_SOURCES}
    INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/tools>
    PUBLIC_LIBS pmpc_sim pmpc_perception pmpc_locomotion)

  # LOOP-CTRL's adapter to pmpc_control's LocomotionController, once it exists. Its presence is
  # also what turns the walking integration tests on (PMPC_SCENARIO_HAS_LOCOMOTION_CONTROLLER).
  set(PMPC_SCENARIO_LOCOMOTION_CONTROLLER
      ${PROJECT_SOURCE_DIR}/src/tools/scenario/locomotion_scenario_controller.cpp)
  if(EXISTS ${PMPC_SCENARIO_LOCOMOTION_CONTROLLER} AND TARGET pmpc_control)
    target_sources(pmpc_scenario PRIVATE ${PMPC_SCENARIO_LOCOMOTION_CONTROLLER})
    target_link_libraries(pmpc_scenario PUBLIC pmpc_control)
    target_compile_definitions(pmpc_scenario PUBLIC PMPC_SCENARIO_HAS_LOCOMOTION_CONTROLLER=1)
  endif()
endif()
