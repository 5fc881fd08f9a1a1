#!/usr/bin/env python3
"""Fuzzed messages on the stack's internal topics (issue 15): the simulated stack at rest
(mission.launch, no mission), and beside the real messages a second publisher sends a few bad
ones per case: clouds without their fields, with data shorter than their size, NaN features,
unknown frames, stamps zero or far ahead, labels that are no PointLabel, a huge cloud; NaN
directions and goals; odometry with NaN or a non-unit quaternion or the wrong frame;
impossible goals (traversability_map is read by the view node alone: views.test). Expected: no node dies (the same pid at the end), each case is named by a
throttled error or warning of the node that reads it, the goals are refused, and the robot
never moves (true speed under 0.05 m/s). Cases are 6 s of sim and wall time apart, longer than
the nodes' throttle periods, so each case gets its own message."""
import math
import time
import unittest
import xmlrpc.client

import numpy as np
import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import NavSatFix, PointCloud2
from std_msgs.msg import Header

from andabata_msgs.cloud_arrays import array_to_cloud, classified_cloud
from andabata_msgs.msg import MotionDirection, NavigationGoal, PointLabel

NODES = ['perception_manager', 'traversability_classifier', 'reactive_navigator',
         'steering_node', 'waypoint_navigator', 'odometry_node']
GAP = 6.0         # [s] of sim and of wall time between cases
WAIT = 300.0      # [s] wall: the stack's start-up (the forest may take 30 s to load)
LEVELS = (Log.WARN, Log.ERROR, Log.FATAL)


def xyz_cloud(header, points, fields=('x', 'y', 'z')):
    cloud = np.zeros(len(points), dtype=[(f, np.float32) for f in fields])
    for i, f in enumerate(fields):
        cloud[f] = points[:, i]
    return array_to_cloud(cloud, header)


def ground(n, seed=3):
    rng = np.random.default_rng(seed)
    r = 8.0 * np.sqrt(rng.uniform(0.05, 1.0, n))
    a = rng.uniform(-math.pi, math.pi, n)
    return np.column_stack([r * np.cos(a), r * np.sin(a), np.full(n, -0.6)])


def short_data(cloud):
    cloud.data = bytes(cloud.data)[:len(cloud.data) // 2]
    return cloud


def feature_cloud(header, names, value=0.1, n=500):
    fields = ['x', 'y', 'z'] + list(names)
    cloud = np.zeros(n, dtype=[(f, np.float32) for f in fields])
    pts = ground(n)
    for i, f in enumerate(('x', 'y', 'z')):
        cloud[f] = pts[:, i]
    for f in names:
        cloud[f] = value
    return array_to_cloud(cloud, header)


def labelled(header, labels=PointLabel.TRAVERSABLE, points=None):
    pts = ground(2000) if points is None else points
    return classified_cloud(pts, np.full(len(pts), labels, dtype=np.uint32), header)


def odom(header, x=0.0, qw=1.0, qz=0.0, child='base_link'):
    msg = Odometry(header=header, child_frame_id=child)
    msg.pose.pose.position.x = x
    msg.pose.pose.orientation.w, msg.pose.pose.orientation.z = qw, qz
    return msg


def nan_pose(msg):
    msg.pose.position.x, msg.pose.orientation.w = float('nan'), 1.0
    return msg


def direction(header, value):
    return MotionDirection(header=header, scan_id=10 ** 6, heading=value, goal_direction=value,
                           direction=value, valid=True)


class Case:
    """One kind of bad message: topic, type, what it is, a builder of it from a header, and the
    nodes that read it (one of them must name it in a warning or an error, with says in it);
    stamp: offset from the clock [s] (None: stamped zero)."""

    def __init__(self, topic, kind, what, build, readers, stamp=0.0, frame='odom', says=''):
        self.topic, self.kind, self.what, self.build = topic, kind, what, build
        self.readers, self.stamp, self.frame, self.says = readers, stamp, frame, says


NAN = float('nan')
# the feature extractor is a nodelet: it logs as its manager
FE, CL, RN, ST, WN = ('perception_manager', 'traversability_classifier', 'reactive_navigator',
                      'steering_node', 'waypoint_navigator')
FEATURES = ['valid', 'normal_verticality', 'height_range', 'height_above_sensor',
            'context_height_range']
CASES = [
    Case('points/levelled', PointCloud2, 'no x, y, z fields',
         lambda h: xyz_cloud(h, ground(500), ('a', 'b', 'c')), [FE], says='feature_extractor'),
    Case('points/levelled', PointCloud2, 'data shorter than its size',
         lambda h: short_data(xyz_cloud(h, ground(500))), [FE], says='feature_extractor'),
    Case('points/levelled', PointCloud2, 'an unknown frame',
         lambda h: xyz_cloud(h, ground(500)), [FE], frame='nowhere', says='feature_extractor'),
    Case('points/levelled', PointCloud2, 'stamped 1000 s ahead',
         lambda h: xyz_cloud(h, ground(500)), [FE], stamp=1000.0, says='feature_extractor'),
    Case('points/levelled', PointCloud2, 'a huge cloud (a million points)',
         lambda h: xyz_cloud(h, ground(1000000)), [FE], says='feature_extractor'),
    Case('points/features', PointCloud2, 'without the forest\'s features',
         lambda h: feature_cloud(h, ['normal_verticality']), [CL]),
    Case('points/features', PointCloud2, 'data shorter than its size',
         lambda h: short_data(feature_cloud(h, FEATURES)), [CL]),
    Case('points/features', PointCloud2, 'NaN features',
         lambda h: feature_cloud(h, FEATURES, value=NAN), [CL]),
    Case('points/no_return', PointCloud2, 'no x, y, z fields',
         lambda h: xyz_cloud(h, ground(50), ('a', 'b', 'c')), [CL]),
    Case('points/no_return', PointCloud2, 'in an unknown frame',
         lambda h: xyz_cloud(h, ground(50)), [CL], frame='nowhere'),
    Case('points/classified', PointCloud2, 'without labels',
         lambda h: xyz_cloud(h, ground(500)), [RN]),
    Case('points/classified', PointCloud2, 'labels that are no PointLabel',
         lambda h: labelled(h, labels=77), [RN]),
    Case('points/classified', PointCloud2, 'in an unknown frame',
         lambda h: labelled(h), [RN], frame='nowhere'),
    Case('points/classified', PointCloud2, 'stamped zero',
         lambda h: labelled(h), [RN], stamp=None),
    Case('points/classified', PointCloud2, 'stamped 1000 s ahead',
         lambda h: labelled(h), [RN], stamp=1000.0),
    Case('points/classified', PointCloud2, 'data shorter than its size',
         lambda h: short_data(labelled(h)), [RN]),
    Case('odom', Odometry, 'NaN position',
         lambda h: odom(h, x=NAN), [RN]),
    Case('odom', Odometry, 'a non-unit quaternion',
         lambda h: odom(h, qw=2.0), [RN]),
    Case('odom', Odometry, 'the wrong frame',
         lambda h: odom(h), [RN], frame='map'),
    Case('navigation_goal', NavigationGoal, 'NaN goal direction',
         lambda h: NavigationGoal(header=h, active=True, valid=True, direction=NAN, distance=5.0), [RN, ST]),
    Case('navigation_goal', NavigationGoal, 'stamped 1000 s ahead',
         lambda h: NavigationGoal(header=h, active=True, valid=True, direction=0.5, distance=5.0), [RN, ST],
         stamp=1000.0),
    Case('motion_direction', MotionDirection, 'NaN direction',
         lambda h: direction(h, NAN), [ST]),
    Case('motion_direction', MotionDirection, 'stamped 1000 s ahead',
         lambda h: direction(h, 0.3), [ST], stamp=1000.0),
    Case('move_base_simple/goal', PoseStamped, 'a NaN position',
         lambda h: nan_pose(PoseStamped(header=h)), [WN]),
    Case('gps_goal', NavSatFix, 'latitude 91 deg',
         lambda h: NavSatFix(header=h, latitude=91.0, longitude=0.0), [WN]),
]


def pids():
    """{node: pid} of our nodes, None where it does not answer."""
    found = {}
    master = rosgraph.Master('/fault_internal_fuzz')
    for node in NODES:
        try:
            _, _, pid = xmlrpc.client.ServerProxy(master.lookupNode('/' + node)).getPid('/fuzz')
        except Exception:  # not registered or not answering: dead
            pid = None
        found[node] = pid
    return found


class InternalFuzz(unittest.TestCase):

    def test_no_node_dies_each_names_the_problem_the_robot_stays(self):
        log, speeds = [], []
        rospy.Subscriber('/rosout', Log, lambda m: log.append(
            (time.monotonic(), m.name.lstrip('/'), m.level, m.msg)), queue_size=1000)
        rospy.Subscriber('ground_truth/odom', Odometry, lambda m: speeds.append(
            math.hypot(m.twist.twist.linear.x, m.twist.twist.linear.y)), queue_size=100)
        classified = []
        rospy.Subscriber('points/classified', PointCloud2, lambda m: classified.append(1),
                         queue_size=1, buff_size=2 ** 24)
        pubs = {}
        for case in CASES:
            if case.topic not in pubs:
                pubs[case.topic] = rospy.Publisher(case.topic, case.kind, queue_size=5)
        deadline = time.monotonic() + WAIT
        while not classified and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
        self.assertTrue(classified, 'the stack did not come up within %.0f s' % WAIT)
        before = pids()
        self.assertNotIn(None, before.values(), 'not all nodes up: %s' % before)
        time.sleep(2.0)  # the test's publishers connected

        silent = []
        for case in CASES:
            start = time.monotonic()
            t0 = rospy.Time.now()
            for _ in range(3):
                now = rospy.Time.now()
                stamp = (rospy.Time(0) if case.stamp is None
                         else now + rospy.Duration(case.stamp))
                pubs[case.topic].publish(case.build(Header(stamp=stamp, frame_id=case.frame)))
                time.sleep(0.3)
            while (time.monotonic() - start < GAP or (rospy.Time.now() - t0).to_sec() < GAP) \
                    and time.monotonic() - start < 60.0:
                time.sleep(0.2)
            said = [(name, text) for t, name, level, text in list(log)
                    if t >= start and level in LEVELS and name in case.readers
                    and case.says in text]
            rospy.loginfo('fuzz %s %s: %s', case.topic, case.what, said)
            if not said:
                silent.append('%s %s (read by %s)' % (case.topic, case.what, case.readers))

        after = pids()
        self.assertEqual(after, before, 'nodes died (pids before and after)')
        self.assertEqual(silent, [], 'no warning or error named these')
        self.assertTrue(speeds, 'no ground truth')
        self.assertLess(max(speeds), 0.05, 'the robot moved')


if __name__ == '__main__':
    rospy.init_node('fault_internal_fuzz_test')
    rostest.rosrun('andabata_bringup', 'fault_internal_fuzz', InternalFuzz)
