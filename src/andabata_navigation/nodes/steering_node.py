#!/usr/bin/env python3
"""steering_node: imu/data + motion_direction + navigation_goal -> cmd_vel (eqs. 5-6, 11).

A command at every imu/data message (50 Hz); zero when no mission is active, the newest map is
older than ~map_timeout, the goal is stale, or the direction is invalid. A watchdog timer sends
zero when the newest imu/data stamp is ~imu_timeout old (the IMU is silent or its data late).
"""
import sys
import threading

import rospy
from dynamic_reconfigure.server import Server
from geometry_msgs.msg import Twist
from sensor_msgs.msg import Imu

from andabata_msgs.msg import MotionDirection, NavigationGoal
from andabata_navigation.cfg import SteeringConfig
from andabata_navigation.odometry import euler_from_quaternion
from andabata_navigation.steering import (DRIVING, MODE_DRIVE, MODE_REVERSE, MODE_TURN,
                                          STOP_IMU_SILENT, Steering, SteeringParams)

MODES = {MotionDirection.DRIVE: MODE_DRIVE, MotionDirection.TURN: MODE_TURN,
         MotionDirection.REVERSE: MODE_REVERSE}


class SteeringNode:

    def __init__(self):
        params = SteeringParams(*(float(rospy.get_param('~' + k)) for k in
                                  ('v_sp', 'g', 'map_timeout', 'imu_timeout', 'goal_timeout')),
                                slow_turns=bool(rospy.get_param('~slow_turns')))
        self.steering = Steering(float(rospy.get_param('robot/y_icr')),
                                 float(rospy.get_param('robot/v_max')), params)
        self.lock = threading.Lock()
        self.reason = None
        self.pub = rospy.Publisher('cmd_vel', Twist, queue_size=10)
        self.dyn = Server(SteeringConfig, self.on_reconfigure)
        rospy.Subscriber('motion_direction', MotionDirection, self.on_direction, queue_size=5)
        rospy.Subscriber('navigation_goal', NavigationGoal, self.on_goal, queue_size=5)
        # Only the newest heading: a node that fell behind commands from current data.
        rospy.Subscriber('imu/data', Imu, self.on_imu, queue_size=1, tcp_nodelay=True)
        rate = float(rospy.get_param('~watchdog_rate', 10.0))
        self.timer = rospy.Timer(rospy.Duration(1.0 / rate), self.on_watchdog)

    def on_reconfigure(self, config, _level):
        with self.lock:
            p = self.steering.params
            p.v_sp, p.g = config.v_sp, config.g
            p.map_timeout, p.imu_timeout = config.map_timeout, config.imu_timeout
            p.goal_timeout = config.goal_timeout
            p.slow_turns = config.slow_turns
        return config

    def on_direction(self, msg):
        if msg.mode not in MODES:
            rospy.logerr_throttle(5.0, 'motion_direction with unknown mode %d: stopping'
                                  % msg.mode)
            with self.lock:
                self.steering.set_direction(False, float('nan'), msg.header.stamp.to_sec())
            return
        with self.lock:
            self.steering.set_direction(msg.valid, msg.direction, msg.header.stamp.to_sec(),
                                        MODES[msg.mode])

    def on_goal(self, msg):
        with self.lock:
            self.steering.set_goal(msg.active and msg.valid, msg.speed, rospy.Time.now().to_sec())

    def on_imu(self, msg):
        q = msg.orientation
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


def main():
    rospy.init_node('steering_node')
    try:
        SteeringNode()
    except (KeyError, ValueError) as err:
        rospy.logfatal('steering_node: bad or missing parameter %s (navigation.launch loads '
                       'andabata_bringup/config/robot.yaml and config/navigation.yaml)' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
