<?xml version="1.0"?>
<!-- ANYmal C on flat ground: sim + perception + controller (controller:=true; otherwise the
     robot stands on sim_node's joint-PD fallback) (+ rviz, + rosbag).
       roslaunch perceptive_mpc flat.launch rviz:=true record:=false -->
<launch>
  <arg name="scenario" default="flat" doc="terrain of the sim: flat | stepping_stones | stairs | gaps | box | obstacle_course"/>
  <arg name="seed" default="0"/>
  <arg name="gait" default="trot" doc="stance | trot | pace | dynamic_walk | static_walk | flying_trot | gallop"/>
  <arg name="speed" default="0.5" doc="forward speed [m/s] until a /cmd_vel arrives"/>
  <arg name="controller" default="false" doc="true: controller_node walks the robot (false: it stands on sim_node's joint-PD fallback)"/>
  <arg name="rviz" default="false" doc="start rviz"/>
  <arg name="record" default="false" doc="rosbag record the run into the file of arg bag"/>
  <arg name="bag" default="$(env HOME)/.ros/perceptive_mpc_flat.bag"/>
  <arg name="mode" default="realtime"/>
  <arg name="duration" default="0" doc="stop after this much sim time [s] (0: never)"/>
  <arg name="terrain_wait" default="5" doc="lockstep: wall seconds the controller waits for perception's terrain"/>
  <arg name="summary_file" default="" doc="controller_node's JSON run summary (empty: none)"/>
  <arg name="sim_config" default="$(find perceptive_mpc)/config/sim.yaml"/>
  <arg name="perception_config" default="$(find perceptive_mpc)/config/perception.yaml"/>
  <include file="$(find perceptive_mpc)/launch/pmpc_world.launch">
    <arg name="terrain" value="$(arg scenario)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="gait" value="$(arg gait)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag" value="$(arg bag)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="summary_file" value="$(arg summary_file)"/>
    <arg name="terrain_wait" value="$(arg terrain_wait)"/>
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="perception_config" value="$(arg perception_config)"/>
  </include>
</launch>
