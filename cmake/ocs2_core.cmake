# ocs2_core: generic optimal control for switched systems (problem definition, Riccati OCP-QP,
# interior-point QP, multiple-shooting SQP, MPC loop, policies, loopshaping). Eigen only.
file(GLOB OCS2_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ocs2_core/src/*.cpp)
pmpc_add_library(ocs2_core
  SOURCES ${OCS2_CORE_SOURCES}
  PUBLIC_LIBS Eigen3::Eigen
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/ocs2_core/include>)
find_package(Threads REQUIRED)
target_link_libraries(ocs2_core PUBLIC Threads::Threads)

# Tests: reference KKT solves use SuiteSparse (UMFPACK), only here.
find_path(OCS2_UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
find_library(OCS2_UMFPACK_LIBRARY umfpack)
file(GLOB OCS2_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/ocs2_core/*.cpp)
pmpc_add_gtest(test_ocs2_core
  SOURCES ${OCS2_CORE_TEST_SOURCES}
  LIBS ocs2_core ${OCS2_UMFPACK_LIBRARY})
if(TARGET test_ocs2_core)
  target_include_directories(test_ocs2_core SYSTEM PRIVATE ${OCS2_UMFPACK_INCLUDE_DIR})
endif()

list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_qp.cpp)
list(APPEND PMPC_CLI_LIBRARIES ocs2_core)
