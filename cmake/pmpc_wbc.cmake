# pmpc_wbc: whole-body control at 400 Hz (thesis ch. 6.6.2, Table 6.1; ch. 5.4.3, Table 5.1):
# dense Goldfarb-Idnani QP solver, task assembly, weighted and strictly hierarchical resolution.
# Depends on Eigen and pmpc_model only.
pmpc_add_library(pmpc_wbc
  SOURCES
    wbc/src/dense_qp_solver.cpp
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/wbc/include>
  PUBLIC_LIBS Eigen3::Eigen)

pmpc_add_gtest(test_wbc_qp
  SOURCES test/wbc/test_dense_qp_solver.cpp
  LIBS pmpc_wbc)
