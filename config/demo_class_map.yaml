# Class map of the demo's simulated detector (demo.launch input:=detections): the class ids it
# publishes in vision_msgs/Detection3DArray and the detection_adapter's ~class_models, loaded
# into both nodes' private namespaces (docs/connect_your_detector.md, "The class map").
# Keys are class ids as strings (the parameter server's keys are strings; '3' matches the
# integer id 3 of vision_msgs' ROS 1 layout); values are models of the node's object_models.
# A class whose model the node does not have (the YCB models outside the ycb scene) is not used.
class_models:
  # The YCB objects of config/scenes/ycb.yaml: their YCB object numbers (data/ycb/003_...).
  '3': ycb_cracker_box
  '4': ycb_sugar_box
  '5': ycb_tomato_soup_can
  '6': ycb_mustard_bottle
  '10': ycb_potted_meat_can
  '11': ycb_banana
  '24': ycb_bowl
  '25': ycb_mug
  # The primitive models of config/default.yaml.
  '101': cube_20cm
  '102': cube_10cm
  '103': sphere_5cm
  '104': peg
  '105': can
