# pmpc_locomotion: the perceptive ANYmal MPC problem of thesis ch. 6.4-6.5 (switched model,
# gaits, references, costs, constraints) on top of ocs2_core, pmpc_model and pmpc_perception.
file(GLOB PMPC_LOCOMOTION_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/locomotion/*.cpp)
pmpc_add_library(pmpc_locomotion
  SOURCES ${PMPC_LOCOMOTION_SOURCES}
  PUBLIC_LIBS ocs2_core pmpc_model pmpc_perception
  PRIVATE_LIBS pmpc_config)

file(GLOB PMPC_LOCOMOTION_TEST_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/test/locomotion/*.cpp)
pmpc_add_gtest(test_locomotion
  SOURCES ${PMPC_LOCOMOTION_TEST_SOURCES}
  LIBS pmpc_locomotion pmpc_config)

# `pmpc plan` takes its terrain from the simulator's scene generators (one truth for both), so
# both locomotion commands are only built when pmpc_sim is.
if(TARGET pmpc_sim)
  list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_plan.cpp
                               ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_mpc.cpp)
  list(APPEND PMPC_CLI_LIBRARIES pmpc_locomotion pmpc_sim)
  # The stepping-stones plan test uses the simulator's scene generator as ground truth.
  if(TARGET test_locomotion)
    target_link_libraries(test_locomotion pmpc_sim)
    target_compile_definitions(test_locomotion PRIVATE PMPC_LOCOMOTION_WITH_SIM)
  endif()
endif()
