<?xml version="1.0"?>
<!-- ANYmal C on the thesis section 5.5 stepping stones (random displacements from `seed`):
     sim + perception + controller (controller:=true; otherwise the robot stands on the start on
     sim_node's joint-PD fallback) (+ rviz, + rosbag).
       roslaunch perceptive_mpc stepping_stones.launch seed:=3 rviz:=true record:=true -->
<launch>
  <arg name="scenario" default="stepping_stones" doc="terrain of the sim: stepping_stones | stairs | gaps | box | obstacle_course | flat"/>
  <arg name="seed" default="0"/>
  <arg name="gait" default="trot" doc="stance | trot | pace | dynamic_walk | static_walk | flying_trot | gallop"/>
  <!-- The start and speed of `pmpc scenario stepping_stones` (scenario_definition.cpp): 0.5 s
       standing, 1 s trotting in place, then 0.25 m/s. The scene is the scenario's, too (sim_node
       builds it with scenario::makeScenario: 2 m platforms). -->
  <arg name="speed" default="0.25" doc="forward speed [m/s] until a /cmd_vel arrives"/>
  <arg name="stand_time" default="0.5" doc="stand this long [s of sim time] before the gait starts"/>
  <arg name="in_place_time" default="1.0" doc="then the gait in place this long [s] before speed"/>
  <arg name="controller" default="false" doc="true: controller_node walks the robot (false: it stands on sim_node's joint-PD fallback)"/>
  <!-- The operator of `pmpc scenario stepping_stones` (ScenarioSpec::commandAt + steered): it
       holds the course (yaw rate 1/s x heading error <= 0.2 rad/s, side step 0.5/s x lateral
       offset <= 0.08 m/s) and stops on the end platform; a /cmd_vel or /gait hands over. -->
  <arg name="operator" default="true" doc="the scenario's operator commands the run (false: the plain start schedule, then speed)"/>
  <arg name="exit_when_done" default="false" doc="end the launch 2 s after the course's end is reached"/>
  <arg name="rviz" default="false" doc="start rviz"/>
  <arg name="record" default="false" doc="rosbag record the run into the file of arg bag"/>
  <arg name="bag" default="$(env HOME)/.ros/perceptive_mpc_$(arg scenario)_$(arg seed).bag"/>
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
    <arg name="stand_time" value="$(arg stand_time)"/>
    <arg name="in_place_time" value="$(arg in_place_time)"/>
    <arg name="controller" value="$(arg controller)"/>
    <arg name="operator" value="$(arg operator)"/>
    <arg name="exit_when_done" value="$(arg exit_when_done)"/>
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
