#!/usr/bin/env python3
"""Synchronous mode holds the clock after a half turn until that scan's first map, and while the
odometry or the steering is late; pause, set_pose; NaN cmd_vel stops."""
import math
import time
import unittest

import rospy
import rostest
from andabata_msgs.msg import PolarTraversabilityMap
from andabata_msgs.srv import SetPose
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool

HALF_TURN = 3.3  # [s] laser.half_turn_period of sim.yaml
RUN_ON = 0.1     # [s] sync.run_on of sim.yaml
MAX_LAG = 0.1    # [s] sync.max_lag of sim.yaml
SPIN_RATE = math.pi / HALF_TURN  # [rad/s]


class SimServices(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.clock = [0.0]
        cls.odom = []
        rospy.Subscriber('/clock', Clock, lambda m: cls.clock.__setitem__(0, m.clock.to_sec()))
        rospy.Subscriber('ground_truth/odom', Odometry, cls.odom.append)
        cls.spin = [0.0]
        rospy.Subscriber('joint_states', JointState, lambda m: cls.spin.__setitem__(
            0, m.position[m.name.index('laser_rotation')]) if 'laser_rotation' in m.name else None)
        cls.map_pub = rospy.Publisher('traversability_map', PolarTraversabilityMap, queue_size=1)
        cls.cmd = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        cls.odom_pub = rospy.Publisher('odom', Odometry, queue_size=1)
        rospy.wait_for_service('bullet_sim/pause', 60)

    def wall_wait(self, cond, timeout):
        end = time.monotonic() + timeout
        while not cond() and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.02)
        return cond()

    def release(self, scan_stamp=None):
        """A first map: of the given 3D scan, else of one newer than any held."""
        stamp = self.clock[0] if scan_stamp is None else scan_stamp
        self.map_pub.publish(PolarTraversabilityMap(scan_id=1, map_index=0,
                                                    scan_stamp=rospy.Time.from_sec(stamp)))

    def held(self):
        """The clock once it has stood still for a second of wall time, else None."""
        t = self.clock[0]
        time.sleep(1.0)
        return t if self.clock[0] == t else None

    def run_on_past_half_turn(self):
        """How far [s] the scanner has turned past its last half turn."""
        return (self.spin[0] % math.pi) / SPIN_RATE

    def test_0_clock_starts_once_the_stack_publishes(self):
        # sim_services.test: ~sync_wait_for = stack_ready
        self.assertTrue(self.wall_wait(lambda: self.map_pub.get_num_connections() > 0, 60))
        time.sleep(2.0)
        self.assertEqual(self.clock[0], 0.0)
        type(self).ready = rospy.Publisher('stack_ready', Clock, queue_size=1)
        self.assertTrue(self.wall_wait(lambda: self.clock[0] > 0.5, 30))

    def test_1_clock_held_until_the_map_of_the_scan_arrives(self):
        self.assertTrue(self.wall_wait(lambda: self.clock[0] > 0.5, 60))
        # Nothing holds before the stack's first map; a map of the first scan arms the hold.
        self.assertTrue(self.wall_wait(lambda: self.map_pub.get_num_connections() > 0, 30))
        self.release(0.0)
        self.assertTrue(self.wall_wait(lambda: self.held() is not None, 60))
        held = self.clock[0]
        # ... RUN_ON past the end of a half turn (within a 2D scan), not the first: its map came
        self.assertGreater(held, HALF_TURN + RUN_ON)
        self.assertAlmostEqual(self.run_on_past_half_turn(), RUN_ON, delta=0.03)
        # a map of an older scan does not release it, the map of the scan just ended does
        scan_start = held - RUN_ON - HALF_TURN
        self.release(scan_start - HALF_TURN + 0.1)
        self.assertEqual(self.held(), held)
        self.release(scan_start + 0.1)
        self.assertTrue(self.wall_wait(lambda: self.clock[0] > held, 30))
        # ... and it holds again after the next half turn
        self.assertTrue(self.wall_wait(lambda: self.held() is not None, 30))
        self.assertAlmostEqual(self.clock[0], held + HALF_TURN, delta=0.1)
        self.assertAlmostEqual(self.run_on_past_half_turn(), RUN_ON, delta=0.03)
        self.release()
        self.assertTrue(self.wall_wait(lambda: self.clock[0] > held + HALF_TURN + 1.0, 30))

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

    def test_5_clock_waits_for_late_steering_and_odometry(self):
        self.release(1e6)  # no more holds for maps
        self.assertTrue(self.wall_wait(lambda: self.odom_pub.get_num_connections() > 0, 30))
        # test_4's cmd_vel has stopped: the clock holds MAX_LAG after the last one arrived
        # (until sync_timeout, 60 s). One more, received at the held time h, lets it run to
        # h + MAX_LAG.
        self.assertTrue(self.wall_wait(lambda: self.held() is not None, 30))  # loaded: not at once
        h = self.clock[0]
        self.cmd.publish(Twist())
        self.assertTrue(self.wall_wait(lambda: self.held() is not None, 30))
        self.assertAlmostEqual(self.clock[0], h + MAX_LAG, delta=0.015)
        # From the first odom on, the clock waits for odom stamps as well.
        h = self.clock[0]
        self.publish_odom(h - 0.05)
        self.assertEqual(self.held(), h)
        self.cmd.publish(Twist())
        self.assertTrue(self.wall_wait(lambda: self.held() is not None, 30))
        self.assertAlmostEqual(self.clock[0], h - 0.05 + MAX_LAG, delta=0.015)
        self.publish_odom(h + 0.05)
        self.assertTrue(self.wall_wait(lambda: self.held() is not None, 30))
        self.assertAlmostEqual(self.clock[0], h + MAX_LAG, delta=0.015)  # cmd_vel's limit

    def publish_odom(self, stamp):
        odom = Odometry()
        odom.header.stamp = rospy.Time.from_sec(stamp)
        self.odom_pub.publish(odom)


if __name__ == '__main__':
    rospy.init_node('sim_services_test')
    rostest.rosrun('andabata_bullet_sim', 'sim_services', SimServices)
