<?xml version="1.0"?>
<!-- Shared body of the scenario launches (flat, stepping_stones, stairs): the ODE world
     (sim_node), the perception pipeline (perception_node), the controller (controller_node),
     robot_state_publisher with the ANYmal C URDF, and optionally rviz and rosbag record. Every parameter file is one of config/*.yaml, the files
     the `pmpc` CLI reads. Simulated time throughout (/use_sim_time). -->
<launch>
  <arg name="terrain" default="flat" doc="flat | stepping_stones | stairs | gaps | box | obstacle_course"/>
  <arg name="seed" default="0" doc="terrain seed (random stone displacements)"/>
  <arg name="mode" default="realtime" doc="sim_node mode: realtime | lockstep"/>
  <arg name="stand_fallback" default="$(eval arg('mode') == 'realtime')" doc="joint-PD stand while no controller publishes joint_torques (default: in real time only; in lockstep the sim waits for the controller from the first tick)"/>
  <arg name="real_time_factor" default="1.0" doc="simulated seconds per wall second (0: as fast as possible)"/>
  <arg name="duration" default="0" doc="stop the simulation after this many simulated seconds (0: never)"/>
  <arg name="gait" default="trot" doc="gait of the controller: stance | trot | pace | dynamic_walk | static_walk | flying_trot | gallop"/>
  <arg name="speed" default="0.5" doc="forward speed command [m/s] until a /cmd_vel arrives"/>
  <arg name="stand_time" default="0" doc="controller: stand this long [s of sim time] before the gait starts (pmpc scenario: 0.5)"/>
  <arg name="in_place_time" default="0" doc="controller: then the gait in place this long [s] before speed (pmpc scenario: 1.0)"/>
  <arg name="terrain_wait" default="5" doc="controller in lockstep: wall seconds to wait for perception's terrain before planning on an older one (the run is then no longer deterministic)"/>
  <arg name="controller" default="false" doc="start controller_node (false: the robot stands on sim_node's fallback)"/>
  <arg name="operator" default="false" doc="the controller follows the operator of `pmpc scenario TERRAIN` (schedule, course holding, stop at the goal) instead of the start schedule"/>
  <arg name="exit_when_done" default="false" doc="with operator: end the launch at the scenario's end (goal + 2 s)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/perceptive_mpc.rviz"/>
  <arg name="record" default="false" doc="rosbag record the run into $(arg bag)"/>
  <arg name="bag" default="$(env HOME)/.ros/perceptive_mpc_$(arg terrain).bag" doc="bag written when record:=true"/>
  <arg name="sim_config" default="$(find perceptive_mpc)/config/sim.yaml"/>
  <arg name="robot_config" default="$(find perceptive_mpc)/config/robot.yaml"/>
  <arg name="perception_config" default="$(find perceptive_mpc)/config/perception.yaml"/>
  <arg name="locomotion_config" default="$(find perceptive_mpc)/config/locomotion.yaml"/>
  <arg name="control_config" default="$(find perceptive_mpc)/config/control.yaml"/>
  <arg name="wbc_config" default="$(find perceptive_mpc)/config/wbc.yaml"/>
  <arg name="summary_file" default="" doc="JSON run summary written by controller_node on shutdown (empty: none)"/>
  <!-- The copy of the ANYmal C URDF with file:// mesh URIs that scripts/setup.sh writes. -->
  <arg name="urdf" default="$(eval optenv('PMPC_CACHE_DIR', env('HOME') + '/.cache/perceptive_mpc') + '/example-robot-data-6.0.0/robots/anymal_c_simple_description/urdf/anymal_file_uris.urdf')"/>
  <!-- The recorder must see the first cloud and tf: sim_node waits for that many subscribers. -->
  <arg name="sinks" default="$(eval 2 if str(arg('record')).lower() in ('true', '1') else 1)"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg urdf)"/>

  <node pkg="perceptive_mpc" type="sim_node" name="sim" output="screen" required="true">
    <param name="mode" value="$(arg mode)"/>
    <param name="terrain" value="$(arg terrain)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="stand_fallback" value="$(arg stand_fallback)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="wait_for_subscribers" value="$(arg sinks)"/>
    <param name="sim_config" value="$(arg sim_config)"/>
    <param name="robot_config" value="$(arg robot_config)"/>
  </node>

  <node pkg="perceptive_mpc" type="perception_node" name="perception" output="screen">
    <param name="perception_config" value="$(arg perception_config)"/>
    <param name="robot_config" value="$(arg robot_config)"/>
  </node>

  <!-- MPC thread + 400 Hz execution (pmpc_control): torques on joint_torques, plan and markers
       on mpc/plan, mpc/markers; in lockstep the sim waits for each of its torque commands. -->
  <node if="$(arg controller)" pkg="perceptive_mpc" type="controller_node" name="controller"
        output="screen" required="$(arg exit_when_done)">
    <param if="$(arg operator)" name="scenario" value="$(arg terrain)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="gait" value="$(arg gait)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="stand_time" value="$(arg stand_time)"/>
    <param name="in_place_time" value="$(arg in_place_time)"/>
    <param name="terrain_wait" value="$(arg terrain_wait)"/>
    <param name="robot_config" value="$(arg robot_config)"/>
    <param name="locomotion_config" value="$(arg locomotion_config)"/>
    <param name="control_config" value="$(arg control_config)"/>
    <param name="wbc_config" value="$(arg wbc_config)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
  </node>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find perceptive_mpc)/rviz/perceptive_mpc.rviz"/>

  <!-- Inputs, states, commands and outputs: enough to replay perception (replay.launch). -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record" output="screen"
        args="--lz4 -O $(arg bag) /depth/points /tf /tf_static /joint_states /odom /imu /contacts /joint_torques /terrain /mpc/plan /cmd_vel /gait"/>
</launch>
