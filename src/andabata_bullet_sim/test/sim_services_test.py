#!/usr/bin/env python3
"""Synchronous mode holds the clock after a half turn; pause, set_pose; NaN cmd_vel stops."""
import time
import unittest

import rospy
import rostest
from andabata_msgs.msg import PolarTraversabilityMap
from andabata_msgs.srv import SetPose
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_srvs.srv import SetBool

HALF_TURN = 3.3


class SimServices(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.clock = [0.0]
        cls.odom = []
        rospy.Subscriber('/clock', Clock, lambda m: cls.clock.__setitem__(0, m.clock.to_sec()))
        rospy.Subscriber('ground_truth/odom', Odometry, cls.odom.append)
        cls.map_pub = rospy.Publisher('traversability_map', PolarTraversabilityMap, queue_size=1)
        cls.cmd = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        rospy.wait_for_service('bullet_sim/pause', 60)

    def wall_wait(self, cond, timeout):
        end = time.monotonic() + timeout
        while not cond() and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.02)
        return cond()

    def release(self):
        self.map_pub.publish(PolarTraversabilityMap(scan_id=1))

    def test_1_clock_held_until_the_map_arrives(self):
        self.assertTrue(self.wall_wait(lambda: self.clock[0] > HALF_TURN - 0.2, 60))
        time.sleep(2.0)  # the simulator runs as fast as it can, yet must be holding now
        held = self.clock[0]
        self.assertLess(held, HALF_TURN + 0.1)
        time.sleep(1.0)
        self.assertEqual(self.clock[0], held)
        t0 = held
        self.assertTrue(self.wall_wait(lambda: (self.release(), self.clock[0] > t0 + 1.0)[1], 30))
        # ... and it holds again after the next half turn
        self.assertTrue(self.wall_wait(lambda: self.clock[0] > 2 * HALF_TURN - 0.2, 30))
        time.sleep(1.0)
        self.assertLess(self.clock[0], 2 * HALF_TURN + 0.1)

    def test_2_pause_stops_the_clock(self):
        pause = rospy.ServiceProxy('bullet_sim/pause', SetBool)
        self.assertTrue(pause(True).success)
        self.release()
        time.sleep(0.5)
        t0 = self.clock[0]
        time.sleep(1.0)
        self.assertEqual(self.clock[0], t0)
        self.assertTrue(pause(False).success)
        self.assertTrue(self.wall_wait(lambda: (self.release(), self.clock[0] > t0 + 0.5)[1], 30))

    def test_3_set_pose_moves_the_robot_and_rejects_bad_poses(self):
        set_pose = rospy.ServiceProxy('bullet_sim/set_pose', SetPose)
        self.assertFalse(set_pose(100.0, 0.0, 0.0).success)
        self.assertTrue(set_pose(5.0, -3.0, 1.0).success)
        n = len(self.odom)
        self.assertTrue(self.wall_wait(lambda: (self.release(), len(self.odom) > n + 5)[1], 30))
        p = self.odom[-1].pose.pose.position
        self.assertAlmostEqual(p.x, 5.0, delta=0.1)
        self.assertAlmostEqual(p.y, -3.0, delta=0.1)

    def test_4_nan_cmd_vel_is_ignored_and_the_robot_stays(self):
        msg = Twist()
        msg.linear.x = float('nan')
        msg.angular.z = 0.2
        p0 = self.odom[-1].pose.pose.position
        t0 = self.clock[0]
        while self.clock[0] < t0 + 2.0 and not rospy.is_shutdown():
            self.cmd.publish(msg)
            self.release()
            time.sleep(0.05)
        p1 = self.odom[-1].pose.pose.position
        self.assertLess(abs(p1.x - p0.x) + abs(p1.y - p0.y), 0.05)


if __name__ == '__main__':
    rospy.init_node('sim_services_test')
    rostest.rosrun('andabata_bullet_sim', 'sim_services', SimServices)
