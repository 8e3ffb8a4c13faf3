<?xml version="1.0"?>
<!-- physics_mapper as a nodelet (physics_mapper/PhysicsMapperNodelet), named "physics_mapper"
     like the node, with config/default.yaml (then an optional overlay) in its private namespace.
     manager:="": a manager of its own is started; else the nodelet is loaded into the running
     manager of that name (e.g. the one of a perception pipeline, to skip serialisation). -->
<launch>
  <arg name="manager" default="" doc="running nodelet manager to load into; empty: start one"/>
  <arg name="params" default="" doc="overlay parameter file loaded after config/default.yaml"/>
  <arg name="output" default="screen" doc="screen or log"/>
  <arg name="own_manager" value="$(eval arg('manager') == '')"/>
  <arg name="manager_name" value="$(eval 'physics_mapper_manager' if arg('manager') == '' else arg('manager'))"/>

  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="physics_mapper_manager" args="manager"
        output="$(arg output)" required="true"/>
  <!-- clear_params: as in physics_mapper.launch, no key of an earlier launch survives. -->
  <node pkg="nodelet" type="nodelet" name="physics_mapper" output="$(arg output)"
        args="load physics_mapper/PhysicsMapperNodelet $(arg manager_name)" clear_params="true">
    <rosparam command="load" file="$(find physics_mapper)/config/default.yaml"/>
    <rosparam if="$(eval arg('params') != '')" command="load" file="$(arg params)"/>
  </node>
</launch>
