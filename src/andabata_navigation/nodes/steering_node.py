#!/usr/bin/env python3
"""steering_node: imu/data + motion_direction + navigation_goal -> cmd_vel (eqs. 5-6, 11).

A command at every imu/data message (50 Hz); zero when no mission is active, the newest map is
older than ~map_timeout, the goal is stale, or the direction is invalid. A watchdog timer sends
zero when the newest imu/data stamp is ~imu_timeout old (the IMU is silent or its data late);
an imu/data message that cannot be used stops at once.
With ~near_field/enabled, every 2D `scan` (40 Hz) gives the near-field speed factors
(andabata_navigation.near_field); none usable for ~near_field/scan_timeout stops the robot.
"""
import sys
import threading

import diagnostic_updater
import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticStatus
from dynamic_reconfigure.server import Server
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Imu, LaserScan

from andabata_msgs.msg import MotionDirection, NavigationGoal
from andabata_msgs.node_diagnostics import NodeDiagnostics
from andabata_navigation.cfg import SteeringConfig
from andabata_navigation.footprint import FootprintError, footprint_param
from andabata_navigation.input_checks import direction_problem, goal_problem, stamp_problem
from andabata_navigation.near_field import NearField, NearFieldParams, ScanError, scan_points
from andabata_navigation.odometry import check_unit_quaternion, euler_from_quaternion
from andabata_navigation.steering import (DRIVING, MODE_DRIVE, MODE_REVERSE, MODE_TURN,
                                          STOP_IMU_SILENT, STOP_NO_MISSION, Steering,
                                          SteeringParams)

MODES = {MotionDirection.DRIVE: MODE_DRIVE, MotionDirection.TURN: MODE_TURN,
         MotionDirection.REVERSE: MODE_REVERSE}


def transform_matrix(tf):
    """4x4 matrix of a geometry_msgs/TransformStamped."""
    q, t = tf.transform.rotation, tf.transform.translation
    x, y, z, w = q.x, q.y, q.z, q.w
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = t.x, t.y, t.z
    return m


class SteeringNode:

    def __init__(self):
        nf = rospy.get_param('~near_field')
        params = SteeringParams(*(float(rospy.get_param('~' + k)) for k in
                                  ('v_sp', 'g', 'map_timeout', 'imu_timeout', 'goal_timeout')),
                                slow_turns=bool(rospy.get_param('~slow_turns')),
                                near_field=bool(nf['enabled']),
                                scan_timeout=float(nf['scan_timeout']))
        self.steering = Steering(float(rospy.get_param('robot/y_icr')),
                                 float(rospy.get_param('robot/v_max')), params)
        self.lock = threading.Lock()
        self.reason = None
        self.max_ahead = float(rospy.get_param('~max_ahead'))
        # before any callback can tick a rate
        d = rospy.get_param('~diagnostics')
        self.diag = NodeDiagnostics()  # publishes every ~diagnostic_period (1 s)
        self.cmd_rate = diagnostic_updater.HeaderlessTopicDiagnostic(
            'cmd_vel', self.diag, diagnostic_updater.FrequencyStatusParam(
                {'min': float(d['rate'][0]), 'max': float(d['rate'][1])}, 0.1, int(d['window'])))
        self.pub = rospy.Publisher('cmd_vel', Twist, queue_size=10)
        self.dyn = Server(SteeringConfig, self.on_reconfigure)
        rospy.Subscriber('motion_direction', MotionDirection, self.on_direction, queue_size=5)
        rospy.Subscriber('navigation_goal', NavigationGoal, self.on_goal, queue_size=5)
        # Only the newest heading: a node that fell behind commands from current data.
        rospy.Subscriber('imu/data', Imu, self.on_imu, queue_size=1, tcp_nodelay=True)
        if params.near_field:
            try:
                footprint = footprint_param(nf['footprint'],
                                            lambda: rospy.get_param('robot_description'))
            except FootprintError as err:
                raise ValueError('~near_field/footprint: %s' % err)
            self.near_field = NearField(footprint, NearFieldParams(
                *(float(nf[k]) for k in ('min_height', 'max_height', 'padding', 'stop_distance',
                                         'slow_distance', 'memory', 'moving_margin',
                                         'match_radius', 'revisit', 'reference_memory',
                                         'sweep_memory'))))
            self.fixed_frame, self.base_frame = str(nf['fixed_frame']), str(nf['base_frame'])
            self.tf = tf2_ros.Buffer(rospy.Duration(10.0))
            self.tf_listener = tf2_ros.TransformListener(self.tf)
            self.blocked = False
            rospy.Subscriber('scan', LaserScan, self.on_scan, queue_size=1, tcp_nodelay=True)
        rate = float(rospy.get_param('~watchdog_rate'))
        self.timer = rospy.Timer(rospy.Duration(1.0 / rate), self.on_watchdog, reset=True)
        self.diag.add('watchdogs', self.diagnose)

    def diagnose(self, stat):
        """The watchdogs' state: OK while driving or idle, ERROR with the IMU silent, else WARN
        (the robot stands: stale map, goal or scan, no direction)."""
        reason = self.reason
        stat.summary(DiagnosticStatus.OK if reason in (DRIVING, STOP_NO_MISSION, None) else
                     DiagnosticStatus.ERROR if reason == STOP_IMU_SILENT else
                     DiagnosticStatus.WARN, reason or 'no imu/data yet')
        if self.steering.params.near_field:
            stat.add('near field', 'obstacle ahead: slowing' if self.blocked else 'clear')

    def on_reconfigure(self, config, _level):
        with self.lock:
            p = self.steering.params
            p.v_sp, p.g = config.v_sp, config.g
            p.map_timeout, p.imu_timeout = config.map_timeout, config.imu_timeout
            p.goal_timeout = config.goal_timeout
            p.slow_turns = config.slow_turns
        return config

    def problem(self, msg):
        """Why a stamped input is unusable ('' none): from the future of the clock."""
        return stamp_problem(msg.header.stamp.to_sec(), rospy.Time.now().to_sec(),
                             self.max_ahead)

    def on_direction(self, msg):
        problem = ('unknown mode %d' % msg.mode if msg.mode not in MODES
                   else direction_problem(msg.valid, msg.direction, msg.heading)
                   or self.problem(msg))
        if problem:
            rospy.logerr_throttle_identical(5.0, 'motion_direction dropped: %s: stopping'
                                            % problem)
            with self.lock:
                self.steering.set_direction(False, float('nan'), msg.header.stamp.to_sec())
            return
        with self.lock:
            self.steering.set_direction(msg.valid, msg.direction, msg.header.stamp.to_sec(),
                                        MODES[msg.mode])

    def on_goal(self, msg):
        problem = goal_problem(msg.active, msg.valid, msg.direction, msg.distance,
                               msg.speed) or self.problem(msg)
        if problem:
            rospy.logerr_throttle_identical(5.0, 'navigation_goal dropped: %s' % problem)
            return
        with self.lock:
            self.steering.set_goal(msg.active and msg.valid, msg.speed, rospy.Time.now().to_sec())

    def on_scan(self, msg):
        """Near-field factors from one 2D scan; a bad scan or a missing TF gives none, and
        the steering stops once the last ones are scan_timeout old."""
        try:
            pts, index = scan_points(msg.angle_min, msg.angle_increment, msg.ranges,
                                     msg.range_min, msg.range_max)
        except ScanError as err:
            rospy.logerr_throttle(5.0, 'steering: near field: bad scan (%s): no factors' % err)
            with self.lock:
                self.steering.bad_scan()
            return
        n = len(msg.ranges)
        first = msg.header.stamp
        last = first + rospy.Duration((n - 1) * max(msg.time_increment, 0.0))
        mid = first + (last - first) * 0.5
        timeout = rospy.Duration(0.1)
        try:
            laser = [transform_matrix(self.tf.lookup_transform(
                self.fixed_frame, msg.header.frame_id, t, timeout)) for t in (first, last)]
            base = transform_matrix(self.tf.lookup_transform(self.fixed_frame, self.base_frame,
                                                             mid, timeout))
        except (tf2_ros.TransformException, rospy.ROSInterruptException) as err:
            rospy.logerr_throttle(5.0, 'steering: near field: no TF for scan in %r (%s): no '
                                  'factors' % (msg.header.frame_id, err))
            return
        # each beam between the poses of the first and the last beam (as the scan assembler)
        frac = (index / max(n - 1, 1))[:, None]
        world = ((1.0 - frac) * (pts @ laser[0][:3, :3].T + laser[0][:3, 3])
                 + frac * (pts @ laser[1][:3, :3].T + laser[1][:3, 3]))
        inv = np.linalg.inv(base)
        in_base = world @ inv[:3, :3].T + inv[:3, 3]
        pose = (base[0, 3], base[1, 3], np.arctan2(base[1, 0], base[0, 0]))
        # A (near) vertical scan plane sees two azimuths only: its direction in the fixed frame
        # (the laser's y axis, mid-scan) tells the near field when it has swept past a point.
        # A horizontal one sees them all in every scan: no direction, the memory alone.
        plane = laser[0][:3, 1] + laser[1][:3, 1]
        vertical = abs(laser[0][2, 2]) < 0.5   # plane normal (laser z) within 30 deg of level
        azimuth = np.arctan2(plane[1], plane[0]) if vertical else None
        with self.lock:
            self.near_field.add_scan(mid.to_sec(), in_base, pose, azimuth)
            forward, backward = self.near_field.limits(pose)
            self.steering.set_near_field(first.to_sec(), forward, backward)
        if (forward < 1.0) != self.blocked:
            self.blocked = forward < 1.0
            rospy.loginfo('steering: near field: %s' % (
                'obstacle %.2f m ahead, speed x %.2f' % (self.near_field.gaps(pose)[0], forward)
                if self.blocked else 'clear ahead'))

    def on_imu(self, msg):
        q = msg.orientation
        try:
            check_unit_quaternion(q.x, q.y, q.z, q.w)
        except ValueError as err:
            rospy.logerr_throttle(5.0, 'steering: imu/data dropped: %s' % err)
            with self.lock:
                v, w, reason = self.steering.on_bad_imu(rospy.Time.now().to_sec())
            self.send(v, w, reason)
            return
        heading = euler_from_quaternion(q.x, q.y, q.z, q.w)[2]
        now = rospy.Time.now()
        stamp = now if msg.header.stamp.is_zero() else msg.header.stamp
        with self.lock:
            v, w, reason = self.steering.on_imu(now.to_sec(), heading, stamp.to_sec())
        self.send(v, w, reason)

    def on_watchdog(self, _event):
        with self.lock:
            reason = self.steering.stop_reason(rospy.Time.now().to_sec())
        if reason == STOP_IMU_SILENT:
            self.send(0.0, 0.0, reason)

    def send(self, v, w, reason):
        if reason != self.reason:
            (rospy.loginfo if reason == DRIVING else rospy.logwarn)('steering: %s' % reason)
            self.reason = reason
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = v, w
        self.pub.publish(cmd)
        self.cmd_rate.tick()


def main():
    rospy.init_node('steering_node')
    try:
        SteeringNode()
    except (KeyError, ValueError) as err:
        rospy.logfatal('steering_node: bad or missing parameter %s (navigation.launch loads '
                       'andabata_description/config/robot.yaml and config/navigation.yaml)' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
