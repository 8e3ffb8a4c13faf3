<?xml version="1.0"?>
<!-- physics_mapper_node fed by a 3D object detector (docs/connect_your_detector.md): the
     detection_adapter reads the detector's vision_msgs/Detection3DArray, gives every detected
     object a stable id and sends the node one SceneHypotheses per array.
       roslaunch physics_mapper detector.launch detections:=/dope/detected_objects \
         class_map:=$PWD/my_class_map.yaml params:=$PWD/my_models.yaml -->
<launch>
  <arg name="detections" default="/detections" doc="the detector's vision_msgs/Detection3DArray topic"/>
  <arg name="class_map" default="$(find physics_mapper)/config/demo_class_map.yaml"
       doc="YAML loaded into the adapter's private namespace: class_models (class id: model) and any other adapter parameter"/>
  <arg name="params" default="" doc="the node's overlay file after config/default.yaml (object_models, static_world, ...)"/>
  <arg name="world_frame" default="" doc="the node's world frame (gravity along -z); empty: the overlay's, else map"/>
  <arg name="depth_topic" default="" doc="a depth image (sensor_msgs/Image) to score the searches against; empty: the overlay's"/>
  <arg name="camera_info_topic" default="" doc="its sensor_msgs/CameraInfo; empty: the overlay's"/>
  <arg name="output" default="screen" doc="output of both nodes: screen or log"/>

  <include file="$(find physics_mapper)/launch/physics_mapper.launch">
    <arg name="params" value="$(arg params)"/>
    <arg name="world_frame" value="$(arg world_frame)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <!-- After the include, so that they override config/default.yaml and the overlay. -->
  <group ns="physics_mapper">
    <param if="$(eval arg('depth_topic') != '')" name="depth_topic" value="$(arg depth_topic)"/>
    <param if="$(eval arg('camera_info_topic') != '')" name="camera_info_topic" value="$(arg camera_info_topic)"/>
  </group>

  <node pkg="physics_mapper" type="detection_adapter" name="detection_adapter" output="$(arg output)" required="true">
    <remap from="detections" to="$(arg detections)"/>
    <remap from="scene_hypotheses" to="/physics_mapper/scene_hypotheses"/>
    <rosparam command="load" file="$(arg class_map)"/>
  </node>
</launch>
