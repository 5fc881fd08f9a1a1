#!/usr/bin/env python3
"""Drivers that publish the wrong names: an IMU stamping another frame than ~imu_frame, a motor
controller with other wheel joint names. Each gets a throttled error naming what is expected,
and the robot stops (no heading for the steering; odometry late, so the near field finds no
transform for the scans); with the right names again it drives."""
import math
import os
import sys
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from sim_harness import SimRobot, wait_for, wait_sim  # noqa: E402

from andabata_msgs.msg import MotionDirection, NavigationGoal  # noqa: E402


class BadDrivers(unittest.TestCase):

    def setUp(self):
        self.cmds, self.log = [], []
        rospy.Subscriber('cmd_vel', Twist, self.cmds.append)
        rospy.Subscriber('/rosout', Log, lambda m: self.log.append(m.msg))
        self.dir_pub = rospy.Publisher('motion_direction', MotionDirection, queue_size=2)
        self.goal_pub = rospy.Publisher('navigation_goal', NavigationGoal, queue_size=2)
        self.scan_pub = rospy.Publisher('scan', LaserScan, queue_size=2)
        self.tf_pub = tf2_ros.TransformBroadcaster()
        self.wheels = (rospy.get_param('/odometry_node/left_wheel_joints'),
                       rospy.get_param('/odometry_node/right_wheel_joints'))
        self.robot = SimRobot(speed=4.0)
        self.robot.joints = self.wheels
        self.robot.hooks.append(self.publish)
        self.robot.start()

    def tearDown(self):
        self.robot.running = False

    def publish(self, now):
        tick = int(round(now.to_sec() * 100))
        if tick % 20 == 0:
            self.goal_pub.publish(NavigationGoal(header=rospy.Header(stamp=now), active=True,
                                                 valid=True, direction=0.3))
            self.dir_pub.publish(MotionDirection(header=rospy.Header(stamp=now), valid=True,
                                                 sector=1, direction=0.3))
        if tick % 4 == 0:  # a clear 25 Hz scan from a horizontal scanner 0.5 m up
            t = TransformStamped()
            t.header.stamp, t.header.frame_id, t.child_frame_id = now, 'base_link', 'laser_link'
            t.transform.translation.z, t.transform.rotation.w = 0.5, 1.0
            self.tf_pub.sendTransform(t)
            n = 360
            self.scan_pub.publish(LaserScan(
                header=rospy.Header(stamp=now - rospy.Duration(0.02), frame_id='laser_link'),
                angle_min=-math.pi, angle_increment=2 * math.pi / n, angle_max=math.pi,
                range_min=0.1, range_max=15.0, ranges=[math.inf] * n))

    def last_cmd_after(self, seconds):
        del self.cmds[:]
        wait_sim(self.robot, seconds)
        self.assertTrue(wait_for(lambda: self.cmds), 'no cmd_vel at all')
        return self.cmds[-1]

    def assertDriving(self, within=30.0):
        """Driving within `within` s of sim time: at the start the odometry, its TF and the
        near field's first scans come up in an order the test does not set."""
        waited = 0.0
        while self.last_cmd_after(1.0).linear.x <= 0.0:
            waited += 1.0
            self.assertLess(waited, within, 'not driving after %g s (sim)' % within)

    def assertStopped(self):
        c = self.last_cmd_after(2.0)
        self.assertEqual((c.linear.x, c.angular.z), (0.0, 0.0))

    def assertLogged(self, *parts):
        self.assertTrue(wait_for(lambda: any(all(p in m for p in parts) for m in self.log)),
                        self.log[-5:])

    def test_wrong_names(self):
        self.assertDriving()
        self.robot.imu_frame = 'phone'
        self.assertStopped()
        self.assertLogged("imu/data dropped: frame_id 'phone', expected 'imu_link'")
        self.robot.imu_frame = 'imu_link'
        self.assertDriving()

        self.robot.joints = (['left_wheel'], ['right_wheel'])
        self.assertStopped()
        self.assertLogged('no recent joint_states with wheel joints %s'
                          % (self.wheels[0] + self.wheels[1]),
                          "joint_states had ['left_wheel', 'right_wheel']")
        self.robot.joints = self.wheels
        self.assertDriving()


if __name__ == '__main__':
    rospy.init_node('bad_drivers_test')
    rostest.rosrun('andabata_navigation', 'bad_drivers', BadDrivers)
