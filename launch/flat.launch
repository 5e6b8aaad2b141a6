<?xml version="1.0"?>
<!-- ANYmal C on flat ground: sim + perception (+ rviz, + rosbag). Until controller_node exists
     the robot stands on sim_node's joint-PD fallback.
       roslaunch perceptive_mpc flat.launch rviz:=true record:=false -->
<launch>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(env HOME)/.ros/perceptive_mpc_flat.bag"/>
  <arg name="mode" default="realtime"/>
  <arg name="duration" default="0"/>
  <arg name="sim_config" default="$(find perceptive_mpc)/config/sim.yaml"/>
  <arg name="perception_config" default="$(find perceptive_mpc)/config/perception.yaml"/>
  <include file="$(find perceptive_mpc)/launch/pmpc_world.launch">
    <arg name="terrain" value="flat"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag" value="$(arg bag)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="perception_config" value="$(arg perception_config)"/>
  </include>
</launch>
