<?xml version="1.0"?>
<!-- The physics_mapper demo: simulated perception (one particle filter per object of a
     ground-truth scene) feeds physics_mapper_node; a console view prints every search, rviz shows
     it. Headless and bounded:
       roslaunch physics_mapper demo.launch scene:=pyramid duration:=20
     With rviz:
       roslaunch physics_mapper demo.launch scene:=pyramid rviz:=true
     With the simulated depth camera (the search scored against its image, selection best_fit):
       roslaunch physics_mapper demo.launch scene:=pyramid depth:=true rviz:=true
     With the perception as a 3D object detector (vision_msgs/Detection3DArray) and the
     detection_adapter between it and the node (docs/connect_your_detector.md):
       roslaunch physics_mapper demo.launch input:=detections -->
<launch>
  <arg name="scene" default="pyramid" doc="config/scenes/NAME.yaml: stack, pyramid, peg_in_hole, sphere_groove, table, ycb"/>
  <arg name="scene_file" default="$(find physics_mapper)/config/scenes/$(arg scene).yaml"
       doc="scene yaml (ground truth + the node's overlay parameters); overrides scene"/>
  <arg name="rviz" default="false" doc="true: start rviz with config/physics_mapper.rviz"/>
  <arg name="depth" default="false"
       doc="true: a simulated depth camera (simulated_perception) feeds the node's depth_topic, selection best_fit"/>
  <arg name="rviz_config"
       default="$(eval find('physics_mapper') + '/config/' + ('physics_mapper_depth' if arg('depth') else 'physics_mapper_wide' if arg('scene') == 'table' else 'physics_mapper_ycb' if arg('scene') == 'ycb' else 'physics_mapper') + '.rviz')"
       doc="rviz configuration; default: config/physics_mapper.rviz (physics_mapper_wide.rviz for the table, physics_mapper_ycb.rviz for ycb, physics_mapper_depth.rviz with depth)"/>
  <arg name="console" default="true" doc="true: print a summary of every search"/>
  <arg name="duration" default="0" doc="wall seconds before the console exits and the whole demo ends; 0: until Ctrl-C"/>
  <arg name="mapper" default="true" doc="false: perception only (for recording a bag)"/>
  <arg name="frame" default="map" doc="world frame of the hypotheses and of the node"/>
  <arg name="rate" default="2.0" doc="perception cycles per second (Hz)"/>
  <arg name="seed" default="" doc="perception seed; empty: the scene's or 0"/>
  <arg name="num_hypotheses" default="" doc="hypotheses per object (M); empty: the scene's or 5"/>
  <arg name="num_particles" default="" doc="particles per object; empty: the scene's or 1000"/>
  <arg name="cycles" default="0" doc="perception cycles before the hypotheses stop (the last map stays); 0: no limit"/>
  <arg name="feedback" default="false" doc="true: the perception's filters take the node's result back (physics_mapper_demo/feedback.py)"/>
  <arg name="debug" default="false" doc="true: DEBUG log level of the node"/>
  <arg name="node_output" default="log" doc="output of the node: log (the console view is the screen) or screen"/>
  <arg name="input" default="hypotheses"
       doc="hypotheses: one ObjectHypotheses topic per object; detections: one Detection3DArray through the detection_adapter"/>
  <arg name="class_map" default="$(find physics_mapper)/config/demo_class_map.yaml"
       doc="with input:=detections: the class ids of the detector and the adapter"/>
  <arg name="use_detections" value="$(eval arg('input') == 'detections')"/>

  <!-- Wall time: a replay.launch run before on the same master leaves /use_sim_time true, and
       without a /clock the perception would then wait forever. -->
  <param name="/use_sim_time" value="false"/>

  <include if="$(arg mapper)" file="$(find physics_mapper)/launch/physics_mapper.launch">
    <arg name="params" value="$(arg scene_file)"/>
    <arg name="world_frame" value="$(arg frame)"/>
    <arg name="debug" value="$(arg debug)"/>
    <arg name="output" value="$(arg node_output)"/>
  </include>

  <!-- clear_params on every node, as on physics_mapper: no key of an earlier launch survives. -->
  <node pkg="physics_mapper" type="simulated_perception.py" name="simulated_perception" output="screen"
        clear_params="true">
    <param name="scene_file" value="$(arg scene_file)"/>
    <param name="frame_id" value="$(arg frame)"/>
    <param name="rate_hz" value="$(arg rate)"/>
    <param name="max_cycles" value="$(arg cycles)"/>
    <param name="depth_camera" value="$(arg depth)"/>
    <param name="feedback" value="$(arg feedback)"/>
    <param if="$(eval arg('seed') != '')" name="seed" value="$(arg seed)"/>
    <param if="$(eval arg('num_hypotheses') != '')" name="num_hypotheses" value="$(arg num_hypotheses)"/>
    <param if="$(eval arg('num_particles') != '')" name="num_particles" value="$(arg num_particles)"/>
    <param name="output" value="$(arg input)"/>
    <rosparam if="$(arg use_detections)" command="load" file="$(arg class_map)"/>
  </node>

  <!-- input:=detections: the node takes the adapter's scenes instead of the scene file's topics. -->
  <group if="$(eval arg('use_detections') and arg('mapper'))">
    <node pkg="physics_mapper" type="detection_adapter" name="detection_adapter" output="$(arg node_output)">
      <remap from="detections" to="/perception/detections"/>
      <remap from="scene_hypotheses" to="/physics_mapper/scene_hypotheses"/>
      <rosparam command="load" file="$(arg class_map)"/>
    </node>
    <rosparam param="physics_mapper/object_topics">[]</rosparam>
    <param name="physics_mapper/sync" value="latest"/>
  </group>

  <!-- depth:=true: the node scores each search against the camera's image (after the include, so
       these override config/default.yaml and the scene file). -->
  <group if="$(eval arg('depth') and arg('mapper'))" ns="physics_mapper">
    <param name="depth_topic" value="/camera/depth/image_rect"/>
    <param name="camera_info_topic" value="/camera/depth/camera_info"/>
    <param name="selection" value="best_fit"/>
  </group>

  <node if="$(arg console)" pkg="physics_mapper" type="demo_console.py" name="demo_console" output="screen"
        required="$(eval float(arg('duration')) > 0)" clear_params="true">
    <rosparam command="load" file="$(arg scene_file)"/>
    <param name="duration_sec" value="$(arg duration)" type="double"/>
    <param if="$(arg use_detections)" name="scene_topic" value="/physics_mapper/scene_hypotheses"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
