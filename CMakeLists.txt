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

# ROS 1 (Debian's packages): the nodes in src/nodes + src/ros and the messages in msg/.
find_package(catkin REQUIRED COMPONENTS
  message_generation roscpp rosgraph_msgs std_msgs geometry_msgs sensor_msgs nav_msgs
  visualization_msgs tf2 tf2_ros rosbag pcl_conversions)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Where scripts/setup.sh put the ANYmal C description (example-robot-data 6.0.0).
set(PMPC_ROBOT_DATA_DIR "$ENV{HOME}/.cache/perceptive_mpc/example-robot-data-6.0.0"
    CACHE PATH "Folder holding robots/anymal_c_simple_description")

# Messages of the ROS layer (msg/); generate_messages must come before catkin_package().
add_message_files(DIRECTORY msg FILES
  FootContact.msg FootContacts.msg Polygon2D.msg PolygonWithHoles.msg PlanarRegion.msg
  SegmentedTerrain.msg PlannedFoothold.msg MpcPlan.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pmpc_config
  CATKIN_DEPENDS message_runtime roscpp std_msgs geometry_msgs sensor_msgs nav_msgs
                 visualization_msgs tf2_ros
)

include(cmake/pmpc_common.cmake)

# One fragment per library; each defines its target, its tests and its CLI commands.
include(cmake/pmpc_config.cmake)
include(cmake/ocs2_core.cmake OPTIONAL)
include(cmake/ocs2_core_slq.cmake OPTIONAL)
include(cmake/pmpc_model.cmake OPTIONAL)
include(cmake/pmpc_perception.cmake OPTIONAL)
include(cmake/pmpc_sim.cmake OPTIONAL)
include(cmake/pmpc_segway.cmake OPTIONAL)
include(cmake/pmpc_locomotion.cmake OPTIONAL)
include(cmake/pmpc_wbc.cmake OPTIONAL)
include(cmake/pmpc_control.cmake OPTIONAL)
include(cmake/pmpc_scenario.cmake OPTIONAL)
include(cmake/pmpc_ros.cmake OPTIONAL)
include(cmake/pmpc_cli.cmake)
