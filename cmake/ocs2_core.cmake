# ocs2_core: generic optimal control for switched systems (problem definition, Riccati OCP-QP,
# interior-point QP, multiple-shooting SQP, MPC loop, policies, loopshaping). Eigen only.
file(GLOB OCS2_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ocs2_core/src/*.cpp)
list(APPEND OCS2_CORE_SOURCES ${PROJECT_SOURCE_DIR}/ocs2_core/src/kernels/dense_kernels.cpp)
pmpc_add_library(ocs2_core
  SOURCES ${OCS2_CORE_SOURCES}
  PUBLIC_LIBS Eigen3::Eigen
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/ocs2_core/include>)
# The Riccati recursion is FLOP bound (~0.5 MFLOP per stage at nx 48, nu 24). Its dense kernels
# live in one translation unit without Eigen or standard-library templates, compiled for the host
# CPU (AVX2/AVX-512 FMA). Compiling Eigen code itself with -march=native is NOT done: Eigen's heap
# alignment follows the instruction set (64 bytes with AVX-512, 16 with SSE2), so Eigen objects
# allocated in a native target and freed in a default one corrupt the heap.
option(OCS2_CORE_NATIVE_KERNELS "Compile the ocs2_core dense kernels with -march=native" ON)
if(OCS2_CORE_NATIVE_KERNELS)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/ocs2_core/src/kernels/dense_kernels.cpp
    PROPERTIES COMPILE_OPTIONS "-march=native;-mprefer-vector-width=512")
endif()
find_package(Threads REQUIRED)
target_link_libraries(ocs2_core PUBLIC Threads::Threads)

# Tests: reference KKT solves use SuiteSparse (UMFPACK), only here.
find_path(OCS2_UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
find_library(OCS2_UMFPACK_LIBRARY umfpack)
file(GLOB OCS2_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/ocs2_core/*.cpp)
pmpc_add_gtest(test_ocs2_core
  SOURCES ${OCS2_CORE_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/src/tools/sqp_config.cpp
  LIBS ocs2_core pmpc_config ${OCS2_UMFPACK_LIBRARY})
if(TARGET test_ocs2_core)
  target_include_directories(test_ocs2_core SYSTEM PRIVATE ${OCS2_UMFPACK_INCLUDE_DIR})
  target_include_directories(test_ocs2_core PRIVATE ${PROJECT_SOURCE_DIR}/src/tools)
endif()

list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_qp.cpp
                             ${PROJECT_SOURCE_DIR}/src/tools/cmd_solve.cpp
                             ${PROJECT_SOURCE_DIR}/src/tools/sqp_config.cpp)
list(APPEND PMPC_CLI_LIBRARIES ocs2_core)
