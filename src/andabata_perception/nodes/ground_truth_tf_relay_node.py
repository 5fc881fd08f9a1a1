#!/usr/bin/env python3
"""Training only: ground_truth/odom -> TF odom -> base_link, standing in for the navigation
odometry node while training data is recorded. Never part of the runtime stack."""
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry


def main():
    rospy.init_node('ground_truth_tf_relay')
    frame = rospy.get_param('~frame_id', 'odom')
    child = rospy.get_param('~child_frame_id', 'base_link')
    broadcaster = tf2_ros.TransformBroadcaster()
    last = [None]

    def relay(odom):
        if odom.header.stamp == last[0]:
            return  # TF_REPEATED_DATA
        last[0] = odom.header.stamp
        t = TransformStamped()
        t.header.stamp = odom.header.stamp
        t.header.frame_id = frame
        t.child_frame_id = child
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = p.x, p.y, p.z
        t.transform.rotation = q
        broadcaster.sendTransform(t)

    rospy.Subscriber('ground_truth/odom', Odometry, relay, queue_size=50)
    rospy.spin()


if __name__ == '__main__':
    main()
