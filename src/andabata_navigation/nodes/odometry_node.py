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

from andabata_navigation.odometry import (DeadReckoning, euler_from_quaternion,
                                          quaternion_from_euler, treads_from_joints)


class OdometryNode:

    def __init__(self):
        self.y_icr = float(rospy.get_param('robot/y_icr'))
        self.wheel_radius = float(rospy.get_param('robot/wheel_radius'))
        self.left = list(rospy.get_param('~left_wheel_joints'))
        self.right = list(rospy.get_param('~right_wheel_joints'))
        if not self.left or not self.right:
            raise ValueError('~left_wheel_joints and ~right_wheel_joints must not be empty')
        self.odom_frame = rospy.get_param('~odom_frame', 'odom')
        self.base_frame = rospy.get_param('~base_frame', 'base_link')
        self.encoder_timeout = float(rospy.get_param('~encoder_timeout', 0.5))
        self.dr = DeadReckoning(self.y_icr, float(rospy.get_param('~max_step', 0.5)))
        self.joint_stamp = None
        self.pub = rospy.Publisher('odom', Odometry, queue_size=20)
        self.tf = tf2_ros.TransformBroadcaster()
        rospy.Subscriber('joint_states', JointState, self.on_joints, queue_size=20)
        rospy.Subscriber('imu/data', Imu, self.on_imu, queue_size=20, tcp_nodelay=True)

    def on_joints(self, msg):
        if not any(n in msg.name for n in self.left + self.right):
            return  # another publisher's joints (e.g. only laser_rotation)
        try:
            vl, vr = treads_from_joints(msg.name, msg.velocity, self.left, self.right,
                                        self.wheel_radius)
        except ValueError as err:
            rospy.logerr_throttle(5.0, 'joint_states dropped: %s' % err)
            return
        self.dr.set_treads(vl, vr)
        self.joint_stamp = msg.header.stamp if not msg.header.stamp.is_zero() else rospy.Time.now()

    def on_imu(self, msg):
        q = msg.orientation
        if abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0) > 0.01:
            rospy.logerr_throttle(5.0, 'imu/data dropped: orientation is not a unit quaternion')
            return
        stamp = msg.header.stamp
        if self.joint_stamp is None or (stamp - self.joint_stamp).to_sec() > self.encoder_timeout:
            self.dr.set_treads(0.0, 0.0)  # no recent encoders: assume standstill, say so
            rospy.logwarn_throttle(10.0, 'no joint_states with wheel joints %s for %.1f s: '
                                   'treads taken as stopped' % (self.left + self.right,
                                                                 self.encoder_timeout))
        try:
            p = self.dr.update(stamp.to_sec(), *euler_from_quaternion(q.x, q.y, q.z, q.w))
        except ValueError as err:
            rospy.logerr_throttle(5.0, 'imu/data dropped: %s' % err)
            return
        quat = quaternion_from_euler(p.roll, p.pitch, p.yaw)
        odom = Odometry()
        odom.header.stamp = stamp
        odom.header.frame_id = self.odom_frame
        odom.child_frame_id = self.base_frame
        odom.pose.pose.position.x, odom.pose.pose.position.y = p.x, p.y
        odom.pose.pose.position.z = p.z
        o = odom.pose.pose.orientation
        o.x, o.y, o.z, o.w = quat
        odom.twist.twist.linear.x = p.v
        odom.twist.twist.angular.z = p.omega
        # Dead reckoning: position uncertainty grows; a nominal diagonal for consumers that read it.
        odom.pose.covariance = [0.0] * 36
        for k, var in zip(range(6), (0.1, 0.1, 0.1, 0.01, 0.01, 0.02)):
            odom.pose.covariance[7 * k] = var
        t = TransformStamped()
        t.header = odom.header
        t.child_frame_id = self.base_frame
        t.transform.translation.x, t.transform.translation.y = p.x, p.y
        t.transform.translation.z = p.z
        t.transform.rotation = odom.pose.pose.orientation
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
