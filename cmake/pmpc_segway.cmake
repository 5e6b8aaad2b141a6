# pmpc_segway: CLF-constrained NMPC on a planar Segway (thesis ch. 4, issue 11). Depends on
# ocs2_core (OcpQp + interior-point QP with hard rows) and Eigen only.
pmpc_add_library(pmpc_segway
  SOURCES
    experiments/segway/src/segway_model.cpp
    experiments/segway/src/segway_clf.cpp
    experiments/segway/src/clf_qp_controller.cpp
    experiments/segway/src/clf_nmpc.cpp
    experiments/segway/src/segway_experiments.cpp
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/experiments/segway/include>
  PUBLIC_LIBS ocs2_core Eigen3::Eigen)

pmpc_add_gtest(test_segway
  SOURCES
    test/segway/test_segway_model.cpp
    test/segway/test_segway_clf.cpp
    test/segway/test_clf_nmpc.cpp
    test/segway/test_segway_dense_kkt.cpp
  LIBS pmpc_segway)

list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_reproduce_segway.cpp)
list(APPEND PMPC_CLI_LIBRARIES pmpc_segway)
