<?xml version="1.0"?>
<!-- Soak test of physics_mapper_node (tools/soak.sh): three live object topics at 100 Hz, service
     clients, and the committed bag replayed in a loop at 10x with its clock (so the whole graph
     runs on simulated time, which jumps back at every loop). tools/soak.py drives the live load,
     measures, prints the report and ends the launch. -->
<launch>
  <arg name="duration_sec" default="600"/>
  <arg name="report_file" default=""/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="physics_mapper" type="physics_mapper_node" name="physics_mapper" output="log" required="true">
    <rosparam command="load" file="$(find physics_mapper)/config/default.yaml"/>
    <rosparam command="load" file="$(find physics_mapper)/tools/soak.yaml"/>
  </node>
  <node pkg="rosbag" type="play" name="rosbag_play" output="log"
        args="--clock -l -r 10 -q $(find physics_mapper)/data/pyramid_hypotheses.bag"/>
  <node pkg="physics_mapper" type="soak.py" name="soak" output="screen" required="true">
    <param name="duration_sec" value="$(arg duration_sec)"/>
    <param name="report_file" value="$(arg report_file)"/>
  </node>
</launch>
