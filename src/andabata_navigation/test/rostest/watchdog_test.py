#!/usr/bin/env python3
"""steering_node's watchdogs zero cmd_vel: IMU silent or late, stale map, no mission, no GPS
direction; and its near field: an obstacle close ahead in the 2D scans stops the drive (not the
turn), no scan or a malformed one stops the robot, and it drives on once the obstacle is gone.
Each state is on /diagnostics (steering_node: watchdogs) with its level."""
import math
import os
import sys
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from dynamic_reconfigure.client import Client
from geometry_msgs.msg import Twist, TransformStamped
from sensor_msgs.msg import LaserScan

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from sim_harness import SimRobot, wait_for, wait_sim  # noqa: E402

from andabata_msgs.msg import MotionDirection, NavigationGoal  # noqa: E402


class Watchdogs(unittest.TestCase):

    def setUp(self):
        self.cmds = []
        rospy.Subscriber('cmd_vel', Twist, self.cmds.append)
        self.status = None   # the newest steering_node: watchdogs on /diagnostics
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diagnostics)
        self.dir_pub = rospy.Publisher('motion_direction', MotionDirection, queue_size=2)
        self.goal_pub = rospy.Publisher('navigation_goal', NavigationGoal, queue_size=2)
        self.goal = dict(active=True, valid=True, direction=0.5)
        self.maps_on = True
        self.scan = 'clear'   # clear | obstacle (0.7 m ahead) | bad (angle_increment 0) | off
        self.scan_pub = rospy.Publisher('scan', LaserScan, queue_size=2)
        self.tf_pub = tf2_ros.TransformBroadcaster()
        self.robot = SimRobot(speed=4.0)
        self.robot.hooks.append(self.publish)
        self.robot.start()

    def tearDown(self):
        self.robot.running = False

    def publish(self, now):
        tick = int(round(now.to_sec() * 100))
        if tick % 20 == 0:
            self.goal_pub.publish(NavigationGoal(header=rospy.Header(stamp=now), **self.goal))
        if self.maps_on and tick % 100 == 0:
            self.dir_pub.publish(MotionDirection(header=rospy.Header(stamp=now), valid=True,
                                                 sector=1, direction=0.3))
        if tick % 2 == 0:  # the robot stands at the origin; a horizontal scanner 0.5 m up
            self.tf_pub.sendTransform([self.transform(now, 'odom', 'base_link', 0.0),
                                       self.transform(now, 'base_link', 'laser_link', 0.5)])
        if tick % 4 == 0 and self.scan != 'off':  # 25 Hz
            n = 360
            ranges = [math.inf] * n
            if self.scan == 'obstacle':
                ranges[n // 2 - 20:n // 2 + 20] = [0.7] * 40   # +-20 deg around straight ahead
            self.scan_pub.publish(LaserScan(
                header=rospy.Header(stamp=now - rospy.Duration(0.02), frame_id='laser_link'),
                angle_min=-math.pi, angle_increment=0.0 if self.scan == 'bad' else 2 * math.pi / n,
                angle_max=math.pi, range_min=0.1, range_max=15.0, ranges=ranges))

    def on_diagnostics(self, msg):
        for st in msg.status:
            if st.name == 'steering_node: watchdogs':
                self.status = st

    def assertDiagnosed(self, level, message, near_field=None):
        """The watchdogs' status comes with this level and message (near field: its value)."""
        def matches():
            st = self.status
            values = dict((kv.key, kv.value) for kv in st.values) if st else {}
            return st is not None and (st.level, st.message) == (level, message) and (
                near_field is None or values.get('near field') == near_field)
        self.assertTrue(wait_for(matches), 'steering_node: watchdogs is %s, expected %s %r'
                        % (self.status and (self.status.level, self.status.message), level,
                           message))

    @staticmethod
    def transform(now, parent, child, z):
        t = TransformStamped()
        t.header.stamp, t.header.frame_id, t.child_frame_id = now, parent, child
        t.transform.translation.z = z
        t.transform.rotation.w = 1.0
        return t

    def last_cmd_after(self, seconds):
        """The last cmd_vel received after `seconds` more of sim time."""
        del self.cmds[:]
        wait_sim(self.robot, seconds)
        self.assertTrue(wait_for(lambda: self.cmds), 'no cmd_vel at all')
        return self.cmds[-1]

    def assertDriving(self):
        c = self.last_cmd_after(1.5)
        self.assertGreater(c.linear.x, 0.0)
        self.assertGreater(c.angular.z, 0.0)       # heading 0, direction 0.3 rad: turn left

    def assertStopped(self, seconds):
        c = self.last_cmd_after(seconds)
        self.assertEqual((c.linear.x, c.angular.z), (0.0, 0.0))

    def test_watchdogs(self):
        self.assertTrue(wait_for(lambda: self.dir_pub.get_num_connections() > 0
                                 and self.goal_pub.get_num_connections() > 0))
        self.assertDriving()
        self.assertDiagnosed(DiagnosticStatus.OK, 'driving', 'clear')

        self.robot.imu_on = False                       # IMU silent -> the timer sends zero
        self.assertStopped(1.0)
        self.assertDiagnosed(DiagnosticStatus.ERROR, 'imu_silent')
        self.robot.imu_on = True
        self.assertDriving()
        self.robot.imu_delay = 0.5                      # IMU data 0.5 s late -> zero as well
        self.assertStopped(1.0)
        self.robot.imu_delay = 0.0
        self.assertDriving()

        self.maps_on = False                            # no new map for > map_timeout
        self.assertStopped(rospy.get_param('/steering_node/map_timeout') + 1.0)
        self.assertDiagnosed(DiagnosticStatus.WARN, 'stale_map')
        self.maps_on = True
        self.assertDriving()

        self.goal['active'] = False                     # mission over
        self.assertStopped(1.0)
        self.assertDiagnosed(DiagnosticStatus.OK, 'no_mission')
        self.goal.update(active=True, valid=False)      # mission runs but no GPS fix
        self.assertStopped(1.0)
        self.goal['valid'] = True
        self.assertDriving()

        # Near field: an obstacle 0.7 m ahead (0.37 m from the footprint's front) stops the
        # drive but not the turn toward the direction; it is remembered for near_field/memory.
        self.scan = 'obstacle'
        c = self.last_cmd_after(1.0)
        self.assertEqual(c.linear.x, 0.0)
        self.assertGreater(c.angular.z, 0.0)
        self.assertDiagnosed(DiagnosticStatus.OK, 'driving', 'obstacle ahead: slowing')
        self.scan = 'clear'
        wait_sim(self.robot, rospy.get_param('/steering_node/near_field/memory') + 2.0)
        self.assertDriving()
        self.scan = 'off'                               # no scan: stop
        self.assertStopped(1.0)
        self.assertDiagnosed(DiagnosticStatus.WARN, 'stale_scan')
        self.scan = 'bad'                               # malformed scans: stop
        self.assertStopped(1.0)
        self.scan = 'clear'
        self.assertDriving()

        # v_sp changes live through dynamic_reconfigure.
        client = Client('steering_node', timeout=30)
        client.update_configuration({'v_sp': 0.2})
        c = self.last_cmd_after(0.5)
        # Heading 0, direction 0.3 rad: slow_turns scales v by cos(0.3).
        slow = rospy.get_param('/steering_node/slow_turns')
        self.assertAlmostEqual(c.linear.x, 0.2 * (math.cos(0.3) if slow else 1.0), places=3)


if __name__ == '__main__':
    rospy.init_node('watchdog_test')
    rostest.rosrun('andabata_navigation', 'watchdogs', Watchdogs)
