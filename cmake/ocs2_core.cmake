# ocs2_core: generic optimal control for switched systems (problem definition, Riccati OCP-QP,
# interior-point QP, multiple-shooting SQP, MPC loop, policies, loopshaping). Eigen only.
file(GLOB OCS2_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ocs2_core/src/*.cpp)
pmpc_add_library(ocs2_core
  SOURCES ${OCS2_CORE_SOURCES}
  PUBLIC_LIBS Eigen3::Eigen
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/ocs2_core/include>)
# The Riccati recursion is FLOP bound (~0.3 MFLOP per stage at nx 48, nu 24) and profits from
# AVX2/AVX-512 FMA. But Eigen's heap alignment follows the instruction set (64 bytes with AVX-512,
# 16 with SSE2), so Eigen objects allocated in a -march=native target and freed in a default one
# corrupt the heap: only enable this when EVERY target of the package is built the same way.
option(OCS2_CORE_NATIVE_ARCH "Compile ocs2_core with -march=native (only safe if ALL targets are)" OFF)
if(OCS2_CORE_NATIVE_ARCH)
  # GCC 12 reports false "maybe-uninitialized" inside its own AVX-512 intrinsics headers.
  target_compile_options(ocs2_core PUBLIC -march=native -Wno-maybe-uninitialized)
endif()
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

list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_qp.cpp
                             ${PROJECT_SOURCE_DIR}/src/tools/cmd_solve.cpp)
list(APPEND PMPC_CLI_LIBRARIES ocs2_core)
