<?xml version="1.0"?>
<!-- Replays a recorded run (flat.launch / stepping_stones.launch with record:=true) through a
     fresh perception_node on the bag's clock: /terrain is computed anew from the recorded clouds
     and tf; test/ros/replay_roundtrip.test checks it equals the recorded /terrain.
       roslaunch perceptive_mpc replay.launch bag:=$HOME/.ros/perceptive_mpc_flat.bag rviz:=true -->
<launch>
  <arg name="bag" doc="bag file written by record:=true"/>
  <arg name="rviz" default="false"/>
  <arg name="rate" default="1.0" doc="playback rate (simulated seconds per wall second)"/>
  <arg name="exit_at_end" default="true" doc="shut the launch down when the bag has played"/>
  <arg name="start_paused" default="false" doc="wait for a call of play/pause_playback (std_srvs/SetBool false)"/>
  <arg name="perception_config" default="$(find perceptive_mpc)/config/perception.yaml"/>
  <arg name="urdf" default="$(eval optenv('PMPC_CACHE_DIR', env('HOME') + '/.cache/perceptive_mpc') + '/example-robot-data-6.0.0/robots/anymal_c_simple_description/urdf/anymal_file_uris.urdf')"/>

  <arg name="pause_flag" value="$(eval '--pause' if str(arg('start_paused')).lower() in ('true', '1') else '')"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg urdf)"/>

  <node pkg="perceptive_mpc" type="perception_node" name="perception" output="screen">
    <param name="perception_config" value="$(arg perception_config)"/>
  </node>

  <!-- Plays the perception inputs only (clouds, tf with robot_state_publisher's leg transforms)
       and starts once perception_node subscribes to each of them, so no cloud is missed. -->
  <node pkg="rosbag" type="play" name="play" output="screen" required="$(arg exit_at_end)"
        args="--clock --rate $(arg rate) --wait-for-subscribers $(arg pause_flag) $(arg bag) --topics /depth/points /tf /tf_static"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find perceptive_mpc)/rviz/perceptive_mpc.rviz"/>
</launch>
