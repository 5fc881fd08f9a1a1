#!/usr/bin/env python3
"""view_node: no subscriber, no input subscribed and nothing drawn; a subscriber gets rgb8
images of ~image_size with the map's and the cloud's colours; a bad map is named on
/diagnostics and gives no image; the last subscriber gone, the inputs are dropped again."""
import time
import unittest

import numpy as np
import rosgraph
import rospy
import rostest
from cv_bridge import CvBridge
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image, PointCloud2

from andabata_msgs.cloud_arrays import classified_cloud
from andabata_msgs.msg import MotionDirection, PointLabel, PolarTraversabilityMap
from andabata_navigation.polar_map import paper_radii
from andabata_navigation.views import CELL_COLOURS, POINT_COLOURS

NODE = '/view_node'


def wait_for(cond, timeout=20.0, what=''):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not rospy.is_shutdown():
        if cond():
            return True
        time.sleep(0.05)
    raise AssertionError('timed out waiting for %s' % what)


def subscribed(topic):
    """Whether view_node subscribes to topic (the master's view)."""
    _, subs, _ = rosgraph.Master('/views_test').getSystemState()
    return any(t == rospy.resolve_name(topic) and NODE in nodes for t, nodes in subs)


def colour_count(img, colour):
    return int(np.all(img == np.array(colour, np.uint8), axis=2).sum())


class Views(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.size = int(rospy.get_param('/view_node/image_size'))
        cls.status = None
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls.on_diagnostics)
        cls.map_pub = rospy.Publisher('traversability_map', PolarTraversabilityMap, queue_size=3)
        cls.dir_pub = rospy.Publisher('motion_direction', MotionDirection, queue_size=3)
        cls.cloud_pub = rospy.Publisher('points/classified', PointCloud2, queue_size=2)
        cls.odom_pub = rospy.Publisher('odom', Odometry, queue_size=2)
        cls.seq = 0

    @classmethod
    def on_diagnostics(cls, msg):
        for s in msg.status:
            if s.name.startswith('view_node'):
                cls.status = s

    def value(self, key, fresh=False):
        """A value of view_node's status; fresh: of a status sent after this call."""
        if fresh:
            Views.status = None
        wait_for(lambda: self.status is not None, what='view_node on /diagnostics')
        return dict((kv.key, kv.value) for kv in self.status.values)[key]

    def publish_inputs(self, labels_count=None, with_labels=True):
        Views.seq += 1
        now = rospy.Time.now()
        radii = paper_radii(1.0682, 10, 10.0)
        labels = np.zeros((32, 9), np.uint8)
        labels[8, 4] = PolarTraversabilityMap.NONTRAVERSABLE
        labels = labels.ravel()[:labels_count]
        m = PolarTraversabilityMap(scan_id=self.seq, map_index=0, num_sectors=32,
                                   sector_width=2 * np.pi / 32, radii=radii.tolist(),
                                   labels=labels.tobytes())
        m.header.stamp, m.header.frame_id = now, 'odom'
        d = MotionDirection(header=m.header, scan_id=self.seq, map_index=0, valid=True,
                            direction=0.2, goal_direction=0.3, heading=0.1)
        self.map_pub.publish(m)
        self.dir_pub.publish(d)
        odom = Odometry()
        odom.header.stamp, odom.header.frame_id = now, 'odom'
        odom.pose.pose.position.x, odom.pose.pose.orientation.w = 5.0, 1.0
        self.odom_pub.publish(odom)
        cloud = classified_cloud([[8.0, 0.0, 0.0], [5.0, 4.0, 0.0]],
                                 [PointLabel.NONTRAVERSABLE, PointLabel.TRAVERSABLE], odom.header)
        if not with_labels:
            cloud.fields = cloud.fields[:3]
        self.cloud_pub.publish(cloud)

    def receive(self, topic, seconds=20.0):
        got = []
        sub = rospy.Subscriber(topic, Image, got.append, queue_size=5)
        wait_for(lambda: sub.get_num_connections() > 0, what='a connection to %s' % topic)
        try:
            wait_for(lambda: self.publish_inputs() or got, seconds, 'an image on %s' % topic)
        finally:
            sub.unregister()
        return got[0]

    def test_1_nothing_without_subscriber(self):
        for _ in range(20):
            self.publish_inputs()
            time.sleep(0.1)
        self.assertEqual(self.value('polar_map images', fresh=True), '0')
        self.assertEqual(self.value('classified_top images'), '0')
        for topic in ('traversability_map', 'motion_direction', 'points/classified', 'odom'):
            self.assertFalse(subscribed(topic), topic)

    def test_2_images_while_subscribed(self):
        bridge = CvBridge()
        msg = self.receive('views/polar_map')
        self.assertEqual((msg.encoding, msg.width, msg.height), ('rgb8', self.size, self.size))
        img = bridge.imgmsg_to_cv2(msg, 'rgb8')
        red = CELL_COLOURS[PolarTraversabilityMap.NONTRAVERSABLE]
        self.assertGreater(colour_count(img, red), 50)   # the one red cell
        # north of the centre (sector 8 starts at 90 deg), none south
        self.assertEqual(colour_count(img[self.size // 2:], red), 0)
        msg = self.receive('views/classified_top')
        self.assertEqual((msg.encoding, msg.width, msg.height), ('rgb8', self.size, self.size))
        img = bridge.imgmsg_to_cv2(msg, 'rgb8')
        # 2 px squares: the obstacle 3 m east of the robot, the ground 4 m north
        self.assertEqual(colour_count(img, POINT_COLOURS[PointLabel.NONTRAVERSABLE]), 4)
        self.assertEqual(colour_count(img, POINT_COLOURS[PointLabel.TRAVERSABLE]), 4)
        reds = np.argwhere(np.all(img == np.array(POINT_COLOURS[PointLabel.NONTRAVERSABLE],
                                                  np.uint8), axis=2))
        self.assertTrue(np.all(reds[:, 1] > self.size / 2 + 10))   # east: right
        # the last subscriber gone: the inputs are dropped
        wait_for(lambda: not subscribed('traversability_map') and not subscribed(
            'points/classified'), what='view_node to unsubscribe its inputs')

    def test_3_bad_map_named_no_image(self):
        got = []
        sub = rospy.Subscriber('views/polar_map', Image, got.append, queue_size=5)
        wait_for(lambda: subscribed('traversability_map'), what='view_node to subscribe')
        time.sleep(0.5)
        del got[:]
        before = int(self.value('polar_map images', fresh=True))
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and self.status.level != DiagnosticStatus.WARN:
            self.publish_inputs(labels_count=10)
            time.sleep(0.2)
        sub.unregister()
        self.assertEqual(self.status.level, DiagnosticStatus.WARN)
        self.assertIn('10 labels for 32 sectors x 9 annuli', self.status.message)
        self.assertEqual(int(self.value('polar_map images')), before)
        self.assertEqual(got, [])

    def test_4_cloud_without_labels_named_no_image(self):
        got = []
        sub = rospy.Subscriber('views/classified_top', Image, got.append, queue_size=5)
        wait_for(lambda: subscribed('points/classified'), what='view_node to subscribe')
        time.sleep(0.5)
        del got[:]
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and "no field 'label'" not in self.status.message:
            self.publish_inputs(with_labels=False)
            time.sleep(0.2)
        sub.unregister()
        self.assertEqual(self.status.level, DiagnosticStatus.WARN)
        self.assertIn("cloud has no field 'label'", self.status.message)
        self.assertEqual(got, [])


if __name__ == '__main__':
    rospy.init_node('views_test')
    rostest.rosrun('andabata_navigation', 'views', Views)
