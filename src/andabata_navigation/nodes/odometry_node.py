#!/usr/bin/env python3
"""odometry_node: wheel encoders (joint_states) + imu/data (+ imu/mag) -> odom and TF
odom -> base_link.

Publishes for every IMU message, stamped with the IMU stamp, so that the scan assembler can level
scans with a TF that is as fresh as the attitude itself: once the encoders of that time have come
(or encoder_timeout later: andabata_navigation.odometry.WheelImuOdometry).

The heading (~yaw_source) is imu/data's yaw or the tilt-compensated imu/mag field, both turned to
true north by ~magnetic_declination (andabata_navigation.odometry.Compass); imu/heading is
imu/data with that heading, for the steering. An IMU message in another frame than ~imu_frame is
dropped with an error naming the expected frame (no odom: the stack stops), as is an IMU update
with no fresh imu/mag reading.
"""
import sys
import threading
from collections import deque

import diagnostic_updater
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState, MagneticField

from andabata_msgs.node_diagnostics import NodeDiagnostics
from andabata_navigation.input_checks import stamp_problem
from andabata_navigation.odometry import (Compass, WheelImuOdometry, euler_from_quaternion,
                                          quaternion_from_euler)

# Dead reckoning: a nominal diagonal for consumers that read covariances.
_VARIANCES = (0.1, 0.1, 0.1, 0.01, 0.01, 0.02)
POSE_COVARIANCE = [_VARIANCES[i // 7] if i % 7 == 0 else 0.0 for i in range(36)]


class OdometryNode:

    def __init__(self):
        self.odo_args = (float(rospy.get_param('robot/y_icr')),
                         float(rospy.get_param('robot/wheel_radius')),
                         list(rospy.get_param('~left_wheel_joints')),
                         list(rospy.get_param('~right_wheel_joints')),
                         float(rospy.get_param('~encoder_timeout')),
                         float(rospy.get_param('~max_step')),
                         float(rospy.get_param('~attitude_tau_roll_pitch')),
                         float(rospy.get_param('~attitude_tau_yaw')),
                         float(rospy.get_param('~attitude_gate')),
                         float(rospy.get_param('~attitude_gate_hold')))
        self.odo = WheelImuOdometry(*self.odo_args)
        self.max_ahead = rospy.Duration(float(rospy.get_param('~max_ahead')))
        self.last_now = rospy.Time.now()
        self.compass = Compass(rospy.get_param('~yaw_source'),
                               float(rospy.get_param('~magnetic_declination')),
                               float(rospy.get_param('~mag_timeout')))
        self.odom_frame = rospy.get_param('~odom_frame')
        self.base_frame = rospy.get_param('~base_frame')
        self.imu_frame = rospy.get_param('~imu_frame')
        self.lock = threading.Lock()  # both callbacks integrate and publish
        self.stamps = deque()  # the stamps of the IMU updates in self.odo, in order
        self.other_joints = None  # names of the newest joint_states without our wheel joints
        # before any callback can tick a rate
        d = rospy.get_param('~diagnostics')
        self.diag = NodeDiagnostics()  # publishes every ~diagnostic_period (1 s)
        self.odom_rate = diagnostic_updater.HeaderlessTopicDiagnostic(
            'odom', self.diag, diagnostic_updater.FrequencyStatusParam(
                {'min': float(d['rate'][0]), 'max': float(d['rate'][1])}, 0.1, int(d['window'])))
        self.pub = rospy.Publisher('odom', Odometry, queue_size=20)
        self.pub_heading = rospy.Publisher('imu/heading', Imu, queue_size=20)
        self.tf = tf2_ros.TransformBroadcaster()
        if self.compass.source == 'mag':
            rospy.Subscriber('imu/mag', MagneticField, self.on_mag, queue_size=20,
                             tcp_nodelay=True)
        # Only the newest tread speeds count: older joint_states would be overwritten anyway.
        rospy.Subscriber('joint_states', JointState, self.on_joints, queue_size=1,
                         tcp_nodelay=True)
        rospy.Subscriber('imu/data', Imu, self.on_imu, queue_size=20, tcp_nodelay=True)
        self.diag.add('odometry', self.diagnose)

    def start_over_if_time_went_back(self):
        """A clock that jumped back (a bag played with --loop, a restarted simulation) starts the
        odometry over at the origin: else every IMU update would be refused as going back."""
        now = rospy.Time.now()
        if now < self.last_now:
            rospy.logwarn('odometry: the clock went back by %.3f s (a bag played again, a '
                          'restarted simulation): starting over' % (self.last_now - now).to_sec())
            self.odo = WheelImuOdometry(*self.odo_args)
            self.stamps.clear()
        self.last_now = now

    def ahead_of_clock(self, topic, stamp):
        """A message stamped further ahead of the clock than ~max_ahead (one from before the
        clock went back, or a driver's wrong stamp) would make every later one go back."""
        problem = stamp_problem(stamp.to_sec(), self.last_now.to_sec(), self.max_ahead.to_sec())
        if problem:
            rospy.logerr_throttle(5.0, '%s dropped: %s' % (topic, problem))
        return bool(problem)

    def diagnose(self, stat):
        with self.lock:
            stale = self.odo.stale
            outlier = self.odo.attitude_filter.outlier
        if outlier is not None:
            stat.summary(DiagnosticStatus.WARN, 'imu/data attitude %.2f rad off the gyro rates\' '
                         'prediction: ignored' % outlier.off)
        else:
            stat.summary(DiagnosticStatus.WARN if stale else DiagnosticStatus.OK,
                         'no recent joint_states: treads taken as stopped' if stale else 'ok')
        stat.add('wheel joints', ' '.join(self.odo.left + self.odo.right))

    def on_joints(self, msg):
        stamp = msg.header.stamp if not msg.header.stamp.is_zero() else rospy.Time.now()
        with self.lock:
            self.start_over_if_time_went_back()
            if self.ahead_of_clock('joint_states', stamp):
                return
            try:
                poses = self.odo.on_joints(stamp.to_sec(), msg.name, msg.velocity)
            except ValueError as err:
                rospy.logerr_throttle(5.0, 'joint_states dropped: %s' % err)
                return
            if not any(n in msg.name for n in self.odo.left + self.odo.right):
                self.other_joints = list(msg.name)
            self.publish(poses)

    def wrong_frame(self, topic, msg):
        if msg.header.frame_id == self.imu_frame:
            return False
        rospy.logerr_throttle(5.0, '%s dropped: frame_id %r, expected %r (~imu_frame; the URDF '
                              'link the IMU is mounted on)' % (
                                  topic, msg.header.frame_id, self.imu_frame))
        return True

    def on_mag(self, msg):
        if self.wrong_frame('imu/mag', msg):
            return
        f = msg.magnetic_field
        with self.lock:
            try:
                self.compass.on_field(msg.header.stamp.to_sec(), f.x, f.y, f.z)
            except ValueError as err:
                rospy.logerr_throttle(5.0, 'imu/mag dropped: %s' % err)

    def on_imu(self, msg):
        if self.wrong_frame('imu/data', msg):
            return
        q, w = msg.orientation, msg.angular_velocity
        stamp = msg.header.stamp.to_sec()
        with self.lock:
            self.start_over_if_time_went_back()
            if self.ahead_of_clock('imu/data', msg.header.stamp):
                return
            try:
                roll, pitch, yaw = euler_from_quaternion(q.x, q.y, q.z, q.w)
                yaw = self.compass.yaw(stamp, roll, pitch, yaw)
                # covariance[0] = -1: the IMU has no rate estimate (sensor_msgs/Imu)
                gyro = None if msg.angular_velocity_covariance[0] == -1 else (w.x, w.y, w.z)
                poses = self.odo.on_imu(stamp, q.x, q.y, q.z, q.w, gyro=gyro, yaw=yaw)
            except ValueError as err:
                rospy.logerr_throttle(5.0, 'imu/data dropped: %s' % err)
                return
            self.stamps.append(msg.header.stamp)
            self.publish(poses)
            attitude = self.odo.attitude_filter
            roll, pitch, yaw = attitude.attitude
            outlier = attitude.outlier
        if outlier is not None:
            rospy.logwarn_throttle(5.0, 'imu/data: attitude %.2f rad off the gyro rates\' '
                                   'prediction for %.1f s (attitude_gate %.2f rad): ignored for up '
                                   'to attitude_gate_hold %.1f s' % (
                                       outlier.off, stamp - outlier.since, attitude.gate,
                                       attitude.gate_hold))
        # The steering turns by this heading (the filtered one), so that it agrees with odom's.
        o = msg.orientation
        o.x, o.y, o.z, o.w = quaternion_from_euler(roll, pitch, yaw)
        self.pub_heading.publish(msg)

    def publish(self, poses):
        if poses and self.odo.stale:
            rospy.logwarn_throttle(10.0, 'no recent joint_states with wheel joints %s (~left_'
                                   'wheel_joints, ~right_wheel_joints)%s: treads taken as stopped'
                                   % (self.odo.left + self.odo.right, '' if self.other_joints
                                      is None else '; joint_states had %s' % self.other_joints))
        for p in poses:
            odom = Odometry()
            odom.header.stamp = self.stamps.popleft()  # p.stamp exactly
            odom.header.frame_id = self.odom_frame
            odom.child_frame_id = self.base_frame
            pos = odom.pose.pose.position
            pos.x, pos.y, pos.z = p.x, p.y, p.z
            o = odom.pose.pose.orientation
            o.x, o.y, o.z, o.w = quaternion_from_euler(p.roll, p.pitch, p.yaw)
            odom.twist.twist.linear.x = p.v
            odom.twist.twist.angular.z = p.omega
            odom.pose.covariance = POSE_COVARIANCE
            t = TransformStamped()
            t.header = odom.header
            t.child_frame_id = self.base_frame
            t.transform.translation.x, t.transform.translation.y = p.x, p.y
            t.transform.translation.z = p.z
            t.transform.rotation = o
            self.tf.sendTransform(t)
            self.pub.publish(odom)
            self.odom_rate.tick()


def main():
    rospy.init_node('odometry_node')
    try:
        OdometryNode()
    except (KeyError, ValueError) as err:
        rospy.logfatal('odometry_node: bad or missing parameter %s (navigation.launch loads '
                       'andabata_description/config/robot.yaml and config/navigation.yaml)' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
