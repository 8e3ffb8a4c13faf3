#!/usr/bin/python3
"""Publishes one static transform for the rostests (this ROS install has no
static_transform_publisher binary). Private parameters: parent, child, xyz [x, y, z],
quaternion [x, y, z, w]."""
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped


def main():
    rospy.init_node('static_tf_publisher')
    transform = TransformStamped()
    transform.header.stamp = rospy.Time.now()
    transform.header.frame_id = rospy.get_param('~parent')
    transform.child_frame_id = rospy.get_param('~child')
    x, y, z = rospy.get_param('~xyz')
    qx, qy, qz, qw = rospy.get_param('~quaternion')
    transform.transform.translation.x, transform.transform.translation.y, transform.transform.translation.z = x, y, z
    r = transform.transform.rotation
    r.x, r.y, r.z, r.w = qx, qy, qz, qw
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    broadcaster.sendTransform(transform)
    rospy.spin()


if __name__ == '__main__':
    main()
