#!/usr/bin/env python3
"""odometry_node: wheel encoders (joint_states) + imu/data -> odom and TF odom -> base_link.

Publishes at every IMU message, stamped with the IMU stamp, so that the scan assembler can level
scans with a TF that is as fresh as the attitude itself.
"""
import sys

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState

from andabata_navigation.odometry import WheelImuOdometry, quaternion_from_euler


class OdometryNode:

    def __init__(self):
        self.odo = WheelImuOdometry(float(rospy.get_param('robot/y_icr')),
                                    float(rospy.get_param('robot/wheel_radius')),
                                    list(rospy.get_param('~left_wheel_joints')),
                                    list(rospy.get_param('~right_wheel_joints')),
                                    float(rospy.get_param('~encoder_timeout', 0.5)),
                                    float(rospy.get_param('~max_step', 0.5)))
        self.odom_frame = rospy.get_param('~odom_frame', 'odom')
        self.base_frame = rospy.get_param('~base_frame', 'base_link')
        self.pub = rospy.Publisher('odom', Odometry, queue_size=20)
        self.tf = tf2_ros.TransformBroadcaster()
        rospy.Subscriber('joint_states', JointState, self.on_joints, queue_size=20)
        rospy.Subscriber('imu/data', Imu, self.on_imu, queue_size=20, tcp_nodelay=True)

    def on_joints(self, msg):
        stamp = msg.header.stamp if not msg.header.stamp.is_zero() else rospy.Time.now()
        try:
            self.odo.on_joints(stamp.to_sec(), msg.name, msg.velocity)
        except ValueError as err:
            rospy.logerr_throttle(5.0, 'joint_states dropped: %s' % err)

    def on_imu(self, msg):
        q = msg.orientation
        stamp = msg.header.stamp
        try:
            p = self.odo.on_imu(stamp.to_sec(), q.x, q.y, q.z, q.w)
        except ValueError as err:
            rospy.logerr_throttle(5.0, 'imu/data dropped: %s' % err)
            return
        if self.odo.stale:
            rospy.logwarn_throttle(10.0, 'no recent joint_states with wheel joints %s: treads '
                                   'taken as stopped' % (self.odo.left + self.odo.right))
        odom = Odometry()
        odom.header.stamp = stamp
        odom.header.frame_id = self.odom_frame
        odom.child_frame_id = self.base_frame
        pos = odom.pose.pose.position
        pos.x, pos.y, pos.z = p.x, p.y, p.z
        o = odom.pose.pose.orientation
        o.x, o.y, o.z, o.w = quaternion_from_euler(p.roll, p.pitch, p.yaw)
        odom.twist.twist.linear.x = p.v
        odom.twist.twist.angular.z = p.omega
        # Dead reckoning: a nominal diagonal for consumers that read covariances.
        odom.pose.covariance = [0.0] * 36
        for k, var in enumerate((0.1, 0.1, 0.1, 0.01, 0.01, 0.02)):
            odom.pose.covariance[7 * k] = var
        t = TransformStamped()
        t.header = odom.header
        t.child_frame_id = self.base_frame
        t.transform.translation.x, t.transform.translation.y = p.x, p.y
        t.transform.translation.z = p.z
        t.transform.rotation = o
        self.tf.sendTransform(t)
        self.pub.publish(odom)


def main():
    rospy.init_node('odometry_node')
    try:
        OdometryNode()
    except (KeyError, ValueError) as err:
        rospy.logfatal('odometry_node: bad or missing parameter %s (navigation.launch loads '
                       'andabata_bringup/config/robot.yaml and config/navigation.yaml)' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
