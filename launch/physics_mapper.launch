<?xml version="1.0"?>
<!-- physics_mapper_node, launched as "physics_mapper": config/default.yaml is loaded into its
     private namespace, then an optional overlay file, then single-value overrides. -->
<launch>
  <!-- A YAML file loaded after config/default.yaml (same keys, private); empty: none. -->
  <arg name="params" default="" doc="overlay parameter file loaded after config/default.yaml"/>
  <!-- Frame in which physics runs (gravity along its -z); empty: the overlay's world_frame, else
       config/default.yaml's (map). Set only when given, so that an overlay's value stays. -->
  <arg name="world_frame" default="" doc="world frame (gravity along -z); empty: the overlay's, else map"/>
  <!-- true: debug-level logging of the node. -->
  <arg name="debug" default="false" doc="true: DEBUG log level for the node"/>
  <!-- Prefix of the node's command, e.g. "xterm -e gdb -ex run (double-dash)args" or "valgrind". -->
  <arg name="launch_prefix" default="" doc="launch-prefix of the node, e.g. valgrind"/>
  <arg name="output" default="screen" doc="screen or log"/>

  <env if="$(arg debug)" name="ROSCONSOLE_CONFIG_FILE" value="$(find physics_mapper)/config/rosconsole_debug.conf"/>

  <!-- clear_params: the node's private namespace is emptied before the files are loaded, so
       that keys left on the master by an earlier launch (a failed overlay, a typo) do not reach
       this one. -->
  <node pkg="physics_mapper" type="physics_mapper_node" name="physics_mapper" output="$(arg output)"
        launch-prefix="$(arg launch_prefix)" required="true" clear_params="true">
    <rosparam command="load" file="$(find physics_mapper)/config/default.yaml"/>
    <rosparam if="$(eval arg('params') != '')" command="load" file="$(arg params)"/>
    <param if="$(eval arg('world_frame') != '')" name="world_frame" value="$(arg world_frame)"/>
  </node>
</launch>
