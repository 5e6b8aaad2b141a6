# pmpc_wbc: whole-body control at 400 Hz (thesis ch. 6.6.2, Table 6.1; ch. 5.4.3, Table 5.1):
# dense Goldfarb-Idnani QP solver, task assembly, weighted and strictly hierarchical resolution.
# Depends on Eigen and pmpc_model only.
pmpc_add_library(pmpc_wbc
  SOURCES
    wbc/src/dense_qp_solver.cpp
    wbc/src/null_space_qr.cpp
    wbc/src/task_resolution.cpp
    wbc/src/wbc_settings.cpp
    wbc/src/wbc_tasks.cpp
    wbc/src/whole_body_controller.cpp
  INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/wbc/include>
  PUBLIC_LIBS Eigen3::Eigen pmpc_model)

pmpc_add_gtest(test_wbc_qp
  SOURCES test/wbc/test_dense_qp_solver.cpp
  LIBS pmpc_wbc)
pmpc_add_gtest(test_wbc
  SOURCES test/wbc/test_whole_body_controller.cpp
  LIBS pmpc_wbc pmpc_model)
target_sources(pmpc_wbc PRIVATE wbc/src/wbc_config.cpp)
target_link_libraries(pmpc_wbc PRIVATE pmpc_config)

pmpc_add_gtest(test_wbc_config
  SOURCES test/wbc/test_wbc_config.cpp
  LIBS pmpc_wbc pmpc_config)

list(APPEND PMPC_CLI_SOURCES ${PROJECT_SOURCE_DIR}/src/tools/cmd_bench_wbc.cpp)
list(APPEND PMPC_CLI_LIBRARIES pmpc_wbc pmpc_model)
