<?xml version="1.0"?>
<!-- ANYmal C on the thesis section 5.5 stepping stones (random displacements from `seed`):
     sim + perception (+ rviz, + rosbag). Until controller_node exists the robot stands on the
     start platform on sim_node's joint-PD fallback.
       roslaunch perceptive_mpc stepping_stones.launch seed:=3 rviz:=true record:=true -->
<launch>
  <arg name="scenario" default="stepping_stones" doc="terrain of the sim: stepping_stones | stairs | gaps | box | obstacle_course | flat"/>
  <arg name="seed" default="0"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(env HOME)/.ros/perceptive_mpc_$(arg scenario)_$(arg seed).bag"/>
  <arg name="mode" default="realtime"/>
  <arg name="duration" default="0"/>
  <arg name="sim_config" default="$(find perceptive_mpc)/config/sim.yaml"/>
  <arg name="perception_config" default="$(find perceptive_mpc)/config/perception.yaml"/>
  <include file="$(find perceptive_mpc)/launch/pmpc_world.launch">
    <arg name="terrain" value="$(arg scenario)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag" value="$(arg bag)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="perception_config" value="$(arg perception_config)"/>
  </include>
</launch>
