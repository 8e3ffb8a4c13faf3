"""Python classes of ``vision_msgs`` messages without the vision_msgs package.

vision_msgs is not packaged for Debian, so the package cannot depend on it. Its ROS 1 layout of
a 3D detection array is kept here (:data:`VISION_MSGS_LAYOUT`, field for field the noetic
release, md5sum ``05c51d9aea1fb4cfdc8effb94f197b6f``); the demo publishes it and tests check it.
A subscriber does not need it: :class:`ClassCache` builds the class of whatever a publisher
sends from the definition in its connection header, as rosbag and rostopic do, or uses the
generated class when vision_msgs is importable and has that md5sum.

Needs genmsg and genpy (the ROS message generators rospy itself uses) and, for the layout's
dependencies (std_msgs, geometry_msgs, sensor_msgs), their .msg files found by rospkg.
"""

import importlib
import os

import genmsg
import genmsg.gentools
import genmsg.msg_loader
import genpy.dynamic

#: The message type the detection adapter reads.
DETECTION_ARRAY_TYPE = "vision_msgs/Detection3DArray"

#: The ROS 1 (noetic) definitions of vision_msgs' 3D detection messages: type -> .msg text.
VISION_MSGS_LAYOUT = {
    "vision_msgs/Detection3DArray": """# The detections of one multi-object 3D detector run.
Header header
# One entry per detected object instance.
Detection3D[] detections
""",
    "vision_msgs/Detection3D": """# One detected object instance.
Header header
# Class and pose hypotheses of the instance; ids not listed score 0.
ObjectHypothesisWithPose[] results
# Box around the instance.
BoundingBox3D bbox
# The points the detection was made from; may be empty.
sensor_msgs/PointCloud2 source_cloud
""",
    "vision_msgs/ObjectHypothesisWithPose": """# One class hypothesis with the pose it implies.
# Numeric class id; its meaning is the detector's (a metadata database).
int64 id
# Confidence, by convention in [0, 1].
float64 score
# Pose of the object's reference point, in the frame of the enclosing header.
geometry_msgs/PoseWithCovariance pose
""",
    "vision_msgs/BoundingBox3D": """# An oriented 3D box (m).
geometry_msgs/Pose center
geometry_msgs/Vector3 size
""",
}

#: md5sum of vision_msgs/Detection3DArray in the ROS 1 noetic release.
NOETIC_DETECTION_ARRAY_MD5 = "05c51d9aea1fb4cfdc8effb94f197b6f"


def system_search_path(packages=("std_msgs", "geometry_msgs", "sensor_msgs")):
    """genmsg search path of installed message packages: {package: [its msg directory]}."""
    import rospkg
    rospack = rospkg.RosPack()
    return dict((p, [os.path.join(rospack.get_path(p), "msg")]) for p in packages)


def full_definition(type_name, definitions, search_path):
    """The full text of ``type_name`` (its definition, then every dependency's after a
    separator line, as a connection header carries it).

    @param definitions dict type -> .msg text of types not on the search path
    @param search_path genmsg search path of the others
    """
    context = genmsg.msg_loader.MsgContext.create_default()
    specs = {}
    for name, text in definitions.items():
        specs[name] = genmsg.msg_loader.load_msg_from_string(context, text, name)
        context.register(name, specs[name])
    for spec in specs.values():
        genmsg.msg_loader.load_depends(context, spec, search_path)
    return genmsg.gentools.compute_full_text(context, specs[type_name])


def dynamic_class(type_name, definition):
    """The genpy class of ``type_name`` built from its full definition text."""
    return genpy.dynamic.generate_dynamic(type_name, definition)[type_name]


_layout_classes = None


def vision_msgs_classes():
    """The classes of vision_msgs' Detection3DArray, Detection3D, ObjectHypothesisWithPose and
    BoundingBox3D, by type name: vision_msgs' own when importable, else built from
    :data:`VISION_MSGS_LAYOUT` (same md5sums, same wire format)."""
    global _layout_classes
    try:
        module = importlib.import_module("vision_msgs.msg")
        return dict((name, getattr(module, name.split("/")[1])) for name in VISION_MSGS_LAYOUT)
    except (ImportError, AttributeError):
        pass
    if _layout_classes is None:
        text = full_definition(DETECTION_ARRAY_TYPE, VISION_MSGS_LAYOUT, system_search_path())
        _layout_classes = genpy.dynamic.generate_dynamic(DETECTION_ARRAY_TYPE, text)
    return dict((name, _layout_classes[name]) for name in VISION_MSGS_LAYOUT)


def detection_array_class():
    """The class of vision_msgs/Detection3DArray (see :func:`vision_msgs_classes`)."""
    return vision_msgs_classes()[DETECTION_ARRAY_TYPE]


def importable_class(type_name):
    """The generated class of ``package/Type`` when its package is importable, else None."""
    package, _, name = type_name.partition("/")
    try:
        return getattr(importlib.import_module(package + ".msg"), name)
    except (ImportError, AttributeError, ValueError):
        return None


class ClassCache(object):
    """The class of each publisher's messages, from its connection header (built once per md5sum)."""

    def __init__(self):
        self.classes = {}

    def resolve(self, header):
        """@param header a connection header (dict with 'type', 'md5sum', 'message_definition')
        @return the class of its messages
        @raise ValueError when the definition cannot be parsed"""
        md5 = header.get("md5sum", "")
        if md5 not in self.classes:
            type_name = header.get("type", "")
            cls = importable_class(type_name)
            if cls is None or cls._md5sum != md5:
                try:
                    cls = dynamic_class(type_name, header.get("message_definition", ""))
                except Exception as e:  # genmsg raises several kinds for a bad text
                    raise ValueError("cannot build %s from its definition: %s" % (type_name, e))
            self.classes[md5] = cls
        return self.classes[md5]
