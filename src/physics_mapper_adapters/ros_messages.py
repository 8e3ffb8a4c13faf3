"""The adapters' results as physics_mapper messages (the one module here that imports messages)."""

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Pose, PoseWithCovariance

from physics_mapper.msg import ObjectHypotheses, PoseHypothesis


def pose_msg(position, quaternion):
    """geometry_msgs/Pose of a position (x, y, z) and a quaternion (x, y, z, w)."""
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = (float(v) for v in quaternion)
    return pose


def object_hypotheses(header, object_id, model, hypotheses, estimate):
    """physics_mapper/ObjectHypotheses of one object.

    @param header its std_msgs/Header (frame of the poses, perception stamp)
    @param hypotheses [(position, quaternion, probability)]
    @param estimate (position, quaternion, 6x6 covariance) or None
    """
    msg = ObjectHypotheses(header=header, object_id=object_id, model=model)
    msg.hypotheses = [PoseHypothesis(pose=pose_msg(p, q), probability=float(w)) for p, q, w in hypotheses]
    if estimate is not None:
        position, quaternion, covariance = estimate
        msg.estimate = [PoseWithCovariance(pose=pose_msg(position, quaternion),
                                           covariance=[float(v) for v in np.reshape(covariance, 36)])]
    return msg


def diagnostics(stamp, name, values, problems_now, problems_before):
    """A DiagnosticArray of one status: WARN when problems were counted since the last one.

    @param values [(key, value)] of the status
    @param problems_now, problems_before the total problem counts now and at the last status
    """
    status = DiagnosticStatus(name=name, hardware_id="none")
    if problems_now > problems_before:
        status.level = DiagnosticStatus.WARN
        status.message = "%d bad inputs since the last status (%d in all)" % (problems_now - problems_before,
                                                                               problems_now)
    else:
        status.level = DiagnosticStatus.OK
        status.message = "ok (%d bad inputs in all)" % problems_now
    status.values = [KeyValue(key=str(k), value=str(v)) for k, v in values]
    array = DiagnosticArray()
    array.header.stamp = stamp
    array.status = [status]
    return array
