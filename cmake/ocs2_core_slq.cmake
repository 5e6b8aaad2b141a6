# SLQ (single-shooting continuous-time DDP, thesis ch. 3.2) inside the ocs2_core target: it reuses
# the problem definition, projection and Policy of the core (included right after ocs2_core.cmake).
target_sources(ocs2_core PRIVATE ${PROJECT_SOURCE_DIR}/ocs2_core/src/slq/riccati_ode.cpp
                                 ${PROJECT_SOURCE_DIR}/ocs2_core/src/slq/slq_solver.cpp
                                 ${PROJECT_SOURCE_DIR}/ocs2_core/src/slq/slq_mpc.cpp)

file(GLOB OCS2_CORE_SLQ_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/ocs2_core/slq/*.cpp)
pmpc_add_gtest(test_ocs2_core_slq SOURCES ${OCS2_CORE_SLQ_TEST_SOURCES} LIBS ocs2_core)
