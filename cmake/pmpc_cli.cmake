# The `pmpc` CLI: main + shared CLI helpers + every command the library fragments appended.
# Commands register themselves (PMPC_REGISTER_COMMAND), so they are linked as sources, not
# through a static library that the linker could drop.
add_executable(pmpc
  src/tools/main.cpp
  src/tools/cli/arg_parser.cpp
  src/tools/cli/command_registry.cpp
  src/tools/cli/timing.cpp
  ${PMPC_CLI_SOURCES})
target_include_directories(pmpc PRIVATE ${PROJECT_SOURCE_DIR}/src/tools ${PMPC_GENERATED_INCLUDE_DIR})
target_link_libraries(pmpc PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json pmpc_config
                                   ${PMPC_CLI_LIBRARIES})
pmpc_strict_warnings(pmpc)
install(TARGETS pmpc RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

pmpc_add_gtest(test_cli
  SOURCES test/tools/test_cli_helpers.cpp src/tools/cli/arg_parser.cpp src/tools/cli/timing.cpp
  LIBS Eigen3::Eigen nlohmann_json::nlohmann_json)
if(TARGET test_cli)
  target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/tools)
endif()
