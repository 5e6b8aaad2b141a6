<?xml version="1.0"?>
<package format="3">
  <name>perceptive_mpc</name>
  <version>0.1.0</version>
  <description>
    Perceptive nonlinear MPC locomotion stack for the quadruped ANYmal C:
    switched-system optimal control (SLQ, multiple-shooting SQP), perception,
    whole-body control, ODE simulation and ROS 1 nodes.
  </description>
  <maintainer email="dev@perceptive-mpc.invalid">perceptive_mpc developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>eigen</depend>
  <depend>urdfdom</depend>
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <depend>libode-dev</depend>
  <depend>libpng-dev</depend>
  <depend>suitesparse</depend>
  <!-- perception -->
  <depend>libopencv-dev</depend>
  <depend>libpcl-dev</depend>

  <!-- ROS 1 layer (src/nodes, src/ros, msg/, launch/, rviz/, test/ros/) -->
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>rosbag</depend>
  <depend>pcl_conversions</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rviz</exec_depend>

  <!-- experiments (pmpc reproduce segway plots through scripts/plot_segway.py) -->
  <exec_depend>python3-matplotlib</exec_depend>

  <!-- README screenshot of rviz on a virtual display (scripts/rviz_screenshot.sh) -->
  <doc_depend>xvfb</doc_depend>
  <doc_depend>xauth</doc_depend>
  <doc_depend>x11-utils</doc_depend>
  <doc_depend>scrot</doc_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>std_srvs</test_depend>
</package>
