cmake_minimum_required(VERSION 3.16)
project(perceptive_mpc LANGUAGES C CXX)

# Release by default: every figure we report is measured in Release.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(catkin REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Where scripts/setup.sh put the ANYmal C description (example-robot-data 6.0.0).
set(PMPC_ROBOT_DATA_DIR "$ENV{HOME}/.cache/perceptive_mpc/example-robot-data-6.0.0"
    CACHE PATH "Folder holding robots/anymal_c_simple_description")

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pmpc_config
)

include(cmake/pmpc_common.cmake)

# One fragment per library; each defines its target, its tests and its CLI commands.
include(cmake/pmpc_config.cmake)
include(cmake/ocs2_core.cmake OPTIONAL)
include(cmake/pmpc_model.cmake OPTIONAL)
include(cmake/pmpc_perception.cmake OPTIONAL)
include(cmake/pmpc_sim.cmake OPTIONAL)
include(cmake/pmpc_locomotion.cmake OPTIONAL)
include(cmake/pmpc_wbc.cmake OPTIONAL)
include(cmake/pmpc_control.cmake OPTIONAL)
include(cmake/pmpc_ros.cmake OPTIONAL)
include(cmake/pmpc_cli.cmake)
