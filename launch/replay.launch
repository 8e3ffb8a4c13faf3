<?xml version="1.0"?>
<!-- Replays recorded hypothesis topics into physics_mapper_node on simulated time:
     rosbag play with clock publishing and /use_sim_time, the node with an overlay parameter file
     (static_world, object_topics of the recorded scene), a console view and optional rviz.
       roslaunch physics_mapper replay.launch bag:=/path/to/hypotheses.bag params:=/path/to/overlay.yaml
     Default: the committed pyramid bag with the pyramid scene's overlay. -->
<launch>
  <arg name="bag" default="$(find physics_mapper)/data/pyramid_hypotheses.bag" doc="bag to play"/>
  <arg name="params" default="$(find physics_mapper)/config/scenes/pyramid.yaml"
       doc="overlay parameter file of the node; must list the bag's hypothesis topics in object_topics"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="delay" default="1.0" doc="seconds to wait after advertising before playing"/>
  <arg name="rviz" default="false" doc="true: start rviz with config/physics_mapper.rviz"/>
  <arg name="rviz_config" default="$(find physics_mapper)/config/physics_mapper.rviz" doc="rviz configuration"/>
  <arg name="console" default="true" doc="true: print a summary of every search"/>
  <arg name="exit_at_end" default="false" doc="true: end the launch when the bag has been played"/>
  <arg name="debug" default="false" doc="true: DEBUG log level of the node"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find physics_mapper)/launch/physics_mapper.launch">
    <arg name="params" value="$(arg params)"/>
    <arg name="debug" value="$(arg debug)"/>
  </include>

  <!-- Only the inputs reach the node: a bag recorded while physics_mapper_node ran holds its
       outputs too, which would reach every subscriber beside the live node's (two results per
       input). They are played under /recorded/ instead, out of the way but still there to
       compare with, and so is /diagnostics, which holds the node's recorded status. /tf is
       played as recorded (a perception may need it): see the README, "Record and replay", for
       the node's own frames in it. -->
  <node pkg="rosbag" type="play" name="rosbag_play" output="screen" required="$(arg exit_at_end)"
        args="--clock -d $(arg delay) -r $(arg rate) $(arg bag)">
    <remap from="/physics_mapper/result" to="/recorded/physics_mapper/result"/>
    <remap from="/physics_mapper/map_markers" to="/recorded/physics_mapper/map_markers"/>
    <remap from="/physics_mapper/hypothesis_markers" to="/recorded/physics_mapper/hypothesis_markers"/>
    <remap from="/physics_mapper/rendered_depth" to="/recorded/physics_mapper/rendered_depth"/>
    <remap from="/physics_mapper/camera_info" to="/recorded/physics_mapper/camera_info"/>
    <remap from="/physics_mapper/parameter_descriptions" to="/recorded/physics_mapper/parameter_descriptions"/>
    <remap from="/physics_mapper/parameter_updates" to="/recorded/physics_mapper/parameter_updates"/>
    <remap from="/diagnostics" to="/recorded/diagnostics"/>
  </node>

  <node if="$(arg console)" pkg="physics_mapper" type="demo_console.py" name="demo_console" output="screen"
        clear_params="true">
    <rosparam command="load" file="$(arg params)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
