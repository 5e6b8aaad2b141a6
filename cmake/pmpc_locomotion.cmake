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
  LIBS pmpc_locomotion)

# cmd_plan.cpp / cmd_bench_mpc.cpp are written but not yet compiled: added once they build.
