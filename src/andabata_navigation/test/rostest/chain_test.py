#!/usr/bin/env python3
"""Node chain odometry_node -> reactive_navigator -> steering_node on a hand-built classified
scan: three maps per scan, a valid direction around an obstacle, cmd_vel within the limits."""
import math
import os
import sys
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from sim_harness import SimRobot, wait_for, wait_sim  # noqa: E402

from andabata_msgs.cloud_arrays import classified_cloud  # noqa: E402
from andabata_msgs.msg import (MotionDirection, NavigationGoal, PointLabel,  # noqa: E402
                               PolarTraversabilityMap)

GOAL = math.radians(28.0)     # inside sector 2 = [22.5, 33.75) deg


def classified_scan():
    """Flat traversable ground to 12 m, a nontraversable wall 1 m ahead of the robot in the goal
    direction (sectors 2 and 3), and NaN points that must be ignored."""
    rng = np.random.default_rng(7)
    n = 30000
    r = 12.0 * np.sqrt(rng.uniform(0.0, 1.0, n))
    a = rng.uniform(-math.pi, math.pi, n)
    ground = np.column_stack([r * np.cos(a), r * np.sin(a), np.zeros(n)])
    labels = np.full(n, PointLabel.TRAVERSABLE, dtype=np.uint32)
    wa = np.radians(rng.uniform(22.6, 45.0, 2000))
    wr = rng.uniform(1.0, 1.4, 2000)
    wall = np.column_stack([wr * np.cos(wa), wr * np.sin(wa), rng.uniform(0, 1, 2000)])
    nan = np.full((50, 3), np.nan)
    pts = np.vstack([ground, wall, nan])
    lab = np.concatenate([labels, np.full(2000, PointLabel.NONTRAVERSABLE),
                          np.full(50, PointLabel.TRAVERSABLE)]).astype(np.uint32)
    return pts, lab


def cloud_msg(stamp, pts, lab):
    return classified_cloud(pts, lab, Header(stamp=stamp, frame_id='odom'))


class NodeChain(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.maps, cls.dirs, cls.cmds, cls.odom, cls.tf, cls.marks = [], [], [], [], [], []
        rospy.Subscriber('traversability_markers', MarkerArray, cls.marks.append)
        rospy.Subscriber('traversability_map', PolarTraversabilityMap, cls.maps.append)
        rospy.Subscriber('motion_direction', MotionDirection, cls.dirs.append)
        rospy.Subscriber('cmd_vel', Twist, cls.cmds.append)
        rospy.Subscriber('odom', Odometry, cls.odom.append)
        rospy.Subscriber('/tf', TFMessage, lambda m: cls.tf.extend(
            t for t in m.transforms if t.child_frame_id == 'base_link'))
        cls.cloud = rospy.Publisher('points/classified', PointCloud2, queue_size=2)
        cls.goal = rospy.Publisher('navigation_goal', NavigationGoal, queue_size=2)
        cls.robot = SimRobot()
        cls.robot.joints = (rospy.get_param('/odometry_node/left_wheel_joints'),
                            rospy.get_param('/odometry_node/right_wheel_joints'))
        cls.robot.hooks.append(cls.publish_goal)
        cls.robot.start()

    @classmethod
    def tearDownClass(cls):
        cls.robot.running = False

    @classmethod
    def publish_goal(cls, now):
        if int(round(now.to_sec() * 100)) % 20 == 0:
            cls.goal.publish(NavigationGoal(header=rospy.Header(stamp=now), active=True,
                                            valid=True, direction=GOAL, distance=20.0))

    def test_1_odometry_and_tf_at_the_imu_stamps(self):
        radius = rospy.get_param('/robot/wheel_radius')
        self.assertTrue(wait_for(lambda: self.odom and self.tf), 'no odom or TF')
        self.robot.yaw = math.radians(30.0)
        self.robot.wheel = 0.3 / radius                  # 0.3 m/s
        wait_sim(self.robot, 2.0)
        self.robot.wheel = 0.0
        wait_sim(self.robot, 1.0)
        o = self.odom[-1]
        dist = math.hypot(o.pose.pose.position.x, o.pose.pose.position.y)
        self.assertGreater(dist, 0.3)                    # ~0.6 m driven, generous bounds
        self.assertLess(dist, 1.0)
        self.assertAlmostEqual(math.atan2(o.pose.pose.position.y, o.pose.pose.position.x),
                               math.radians(30.0), delta=0.05)
        self.assertEqual(o.header.frame_id, 'odom')
        self.assertEqual(o.child_frame_id, 'base_link')
        # Every TF and odom stamp is the stamp of an IMU message.
        imu = set(self.robot.imu_stamps)
        self.assertEqual({t.header.stamp for t in self.tf} - imu, set())
        self.assertEqual({m.header.stamp for m in self.odom} - imu, set())
        self.assertGreater(len(self.tf), 100)
        self.assertEqual(self.tf[-1].transform.translation.x, o.pose.pose.position.x)

    def test_2_three_maps_and_bounded_cmd_vel(self):
        y_icr, v_max = rospy.get_param('/robot/y_icr'), rospy.get_param('/robot/v_max')
        t_d = rospy.get_param('/reactive_navigator/t_d')
        self.robot.yaw = 0.0
        self.assertTrue(wait_for(lambda: self.odom and self.cloud.get_num_connections() > 0),
                        'no odom from odometry_node or reactive_navigator not subscribed')
        # Cmd_vel before any map: the stale-map watchdog keeps the robot still.
        self.assertTrue(wait_for(lambda: self.cmds))
        self.assertTrue(all(c.linear.x == 0.0 and c.angular.z == 0.0 for c in self.cmds))
        here = self.odom[-1].pose.pose.position
        shift = np.array([here.x, here.y, 0.0])        # the scan is built around the robot

        pts, lab = classified_scan()
        pts += shift
        bad = cloud_msg(rospy.Time.from_sec(self.robot.now()), pts, lab)
        bad.fields = bad.fields[:3]
        self.cloud.publish(bad)              # no label field: dropped with an error
        wait_sim(self.robot, 1.0)
        self.assertEqual(self.maps, [], 'a cloud without label field made a map')

        self.cloud.publish(cloud_msg(rospy.Time.from_sec(self.robot.now()), pts, lab))
        self.assertTrue(wait_for(lambda: len(self.maps) >= 3, 60.0), 'fewer than three maps')
        wait_sim(self.robot, 2.0 * t_d)
        scan_maps = [m for m in self.maps if m.scan_id == self.maps[0].scan_id]
        self.assertEqual([m.map_index for m in scan_maps], [0, 1, 2])
        stamps = [m.header.stamp.to_sec() for m in scan_maps]
        self.assertTrue(stamps[0] < stamps[1] < stamps[2])
        m = scan_maps[0]
        self.assertEqual(m.num_sectors, 32)
        self.assertEqual(len(bytearray(m.labels)), 32 * 9)
        self.assertEqual(sum(m.point_counts), sum(m.traversable_counts)
                         + sum(m.nontraversable_counts))     # no NaN point was counted
        labels = np.frombuffer(bytes(m.labels), np.uint8).reshape(32, 9)
        self.assertEqual(labels[2, 0], PolarTraversabilityMap.NONTRAVERSABLE)
        self.assertEqual(labels[16, 4], PolarTraversabilityMap.TRAVERSABLE)

        self.assertTrue(wait_for(lambda: len(self.dirs) >= 3))
        d = self.dirs[0]
        self.assertTrue(d.valid)
        self.assertNotIn(d.sector, (2, 3), 'chose a blocked sector')
        off = abs(math.remainder(d.direction - GOAL, 2 * math.pi))
        # The clearance rule keeps every centre line 0.45 m from the wall 1 m ahead: the robot
        # leaves it about 40 deg to one side, no farther.
        self.assertLess(off, math.radians(60.0), 'strayed far from the goal around the wall')
        self.assertAlmostEqual(d.goal_direction, GOAL, places=6)

        # Markers for rviz: every cell as two quads (12 vertices) and the chosen direction.
        self.assertTrue(wait_for(lambda: self.marks))
        cells = self.marks[0].markers[0]
        self.assertEqual(cells.type, Marker.TRIANGLE_LIST)
        self.assertEqual(len(cells.points), 32 * 9 * 12)
        self.assertEqual(len(cells.colors), len(cells.points))
        self.assertEqual(self.marks[0].markers[1].action, Marker.ADD)

        # The robot drives: v_sp, a turn toward d, treads within v_max (eqs. 5-6).
        self.assertTrue(wait_for(lambda: any(c.linear.x > 0.0 for c in self.cmds)),
                        'no nonzero cmd_vel after a valid direction')
        for c in self.cmds:
            self.assertLessEqual(abs(c.linear.x) + y_icr * abs(c.angular.z), v_max + 1e-9)
            self.assertLessEqual(c.linear.x, rospy.get_param('/steering_node/v_sp') + 1e-9)
        moving = [c for c in self.cmds if c.linear.x > 0.0][-1]
        self.assertEqual(math.copysign(1.0, moving.angular.z),
                         math.copysign(1.0, math.atan2(math.sin(self.dirs[-1].direction),
                                                       math.cos(self.dirs[-1].direction))))


if __name__ == '__main__':
    rospy.init_node('chain_test')
    rostest.rosrun('andabata_navigation', 'chain', NodeChain)
