"""The tests' own vision_msgs classes, built from the .msg files in vision_msgs/msg/ beside this
file (the ROS 1 noetic layout) with genmsg and genpy, as a detector with vision_msgs installed
would publish them. Nothing of physics_mapper_adapters is used, so that the adapter is tested
against a definition it does not own."""

import os

import genmsg
import genmsg.gentools
import genmsg.msg_loader
import genpy.dynamic
import rospkg

HERE = os.path.dirname(os.path.realpath(__file__))
ARRAY_TYPE = "vision_msgs/Detection3DArray"


def vision_msgs_classes():
    """dict type name -> class of Detection3DArray and every type it uses."""
    rospack = rospkg.RosPack()
    search_path = {"vision_msgs": [os.path.join(HERE, "vision_msgs", "msg")]}
    for package in ("std_msgs", "geometry_msgs", "sensor_msgs"):
        search_path[package] = [os.path.join(rospack.get_path(package), "msg")]
    context = genmsg.msg_loader.MsgContext.create_default()
    spec = genmsg.msg_loader.load_msg_by_type(context, ARRAY_TYPE, search_path)
    genmsg.msg_loader.load_depends(context, spec, search_path)
    return genpy.dynamic.generate_dynamic(ARRAY_TYPE, genmsg.gentools.compute_full_text(context, spec))
