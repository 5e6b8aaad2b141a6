<?xml version="1.0"?>
<!-- Replays a recorded run (flat.launch / stepping_stones.launch with record:=true) through a
     fresh perception_node on the bag's clock: /terrain is computed anew from the recorded clouds
     and tf (test/ros/replay_roundtrip.test checks it equals the recorded /terrain). With
     plan:=true (default) planner_node runs the MPC in planning mode on it: it plans from the
     recorded robot state (/odom, /joint_states) and publishes mpc/plan and mpc/markers, so a
     terrain run can be inspected in rviz.
       roslaunch perceptive_mpc replay.launch bag:=$HOME/.ros/perceptive_mpc_stepping_stones_0.bag rviz:=true -->
<launch>
  <arg name="bag" doc="bag file written by record:=true"/>
  <arg name="rviz" default="false"/>
  <arg name="plan" default="true" doc="run the MPC in planning mode on the replayed terrain and recorded state"/>
  <arg name="gait" default="trot" doc="gait of the planner"/>
  <arg name="speed" default="0.5" doc="forward speed command of the planner [m/s]"/>
  <arg name="plan_period" default="0.1" doc="one MPC update every this much bag time [s]"/>
  <arg name="rate" default="1.0" doc="playback rate (simulated seconds per wall second)"/>
  <arg name="exit_at_end" default="true" doc="shut the launch down when the bag has played"/>
  <arg name="start_paused" default="false" doc="wait for a call of play/pause_playback (std_srvs/SetBool false)"/>
  <arg name="perception_config" default="$(find perceptive_mpc)/config/perception.yaml"/>
  <arg name="locomotion_config" default="$(find perceptive_mpc)/config/locomotion.yaml"/>
  <arg name="robot_config" default="$(find perceptive_mpc)/config/robot.yaml"/>
  <arg name="urdf" default="$(eval optenv('PMPC_CACHE_DIR', env('HOME') + '/.cache/perceptive_mpc') + '/example-robot-data-6.0.0/robots/anymal_c_simple_description/urdf/anymal_file_uris.urdf')"/>

  <arg name="pause_flag" value="$(eval '--pause' if str(arg('start_paused')).lower() in ('true', '1') else '')"/>
  <!-- The planner also needs the recorded robot state. -->
  <arg name="state_topics" value="$(eval '/odom /joint_states' if str(arg('plan')).lower() in ('true', '1') else '')"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg urdf)"/>

  <node pkg="perceptive_mpc" type="perception_node" name="perception" output="screen">
    <param name="perception_config" value="$(arg perception_config)"/>
  </node>

  <node if="$(arg plan)" pkg="perceptive_mpc" type="planner_node" name="planner" output="screen">
    <param name="gait" value="$(arg gait)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="update_period" value="$(arg plan_period)"/>
    <param name="locomotion_config" value="$(arg locomotion_config)"/>
    <param name="robot_config" value="$(arg robot_config)"/>
  </node>

  <!-- Plays the perception inputs (clouds, tf, the contacts whose feet the start-up fill takes;
       plus the robot state for the planner) and starts once every one of them has a subscriber, so
       no cloud is missed. An outgoing queue of 5000 messages per topic (default 100: 0.06 s of
       the 400 Hz tf): a perception_node stalled by load must not lose a transform, or its tf2
       interpolates a pose a hair off the recorded run's. -->
  <node pkg="rosbag" type="play" name="play" output="screen" required="$(arg exit_at_end)"
        args="--clock --queue 5000 --rate $(arg rate) --wait-for-subscribers $(arg pause_flag) $(arg bag) --topics /depth/points /tf /tf_static /contacts $(arg state_topics)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find perceptive_mpc)/rviz/perceptive_mpc.rviz"/>
</launch>
