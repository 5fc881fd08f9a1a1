#!/usr/bin/env python3
"""The three perception nodes wired together (launch/perception.launch) on the committed
simulator scan: publishes it as points/levelled with its scan centre in TF, and checks
points/features and points/classified; first the bad inputs (wrong field layout, empty cloud,
non-finite points), each refused or handled with an error naming it, the nodes still running.
~search_backend: the backend the launch file set for the feature extractor."""
import os
import unittest

import numpy as np
import rospkg
import rospy
import rostest
import tf2_ros
from andabata_msgs.msg import PointLabel
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from andabata_msgs.cloud_arrays import CLASSIFIED, array_to_cloud, cloud_to_array

LEVELLED = CLASSIFIED  # points/levelled has the same fields: x, y, z, the simulator's label


class PipelineCheck(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        path = os.path.join(rospkg.RosPack().get_path('andabata_perception'), 'data', 'fixture_scan.npz')
        with np.load(path) as d:
            cls.xyz, cls.label, cls.centre = d['xyz'], d['label'], d['centre']
        cls.received = {'points/features': [], 'points/classified': []}
        for topic, store in cls.received.items():
            rospy.Subscriber(topic, PointCloud2, store.append, queue_size=10, buff_size=1 << 24)
        cls.log = []
        rospy.Subscriber('/rosout', Log, cls.log.append, queue_size=100)
        cls.levelled = rospy.Publisher('points/levelled', PointCloud2, queue_size=5)
        cls.features = rospy.Publisher('points/features', PointCloud2, queue_size=5)
        cls.tf = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.frame_id, t.child_frame_id = 'odom', 'laser_link'
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = map(float, cls.centre)
        t.transform.rotation.w = 1.0
        cls.tf.sendTransform(t)
        deadline = rospy.Time.now() + rospy.Duration(60.0)
        while rospy.Time.now() < deadline and (cls.levelled.get_num_connections() < 2 or
                                               cls.features.get_num_connections() < 2):
            rospy.sleep(0.1)  # the feature extractor + us, the classifier + us
        rospy.sleep(1.0)  # our /rosout subscription reaches the nodes started last

    def publish_and_wait(self, pub, cloud, topic, seconds):
        """What `topic` carries with the stamp of `cloud` within `seconds` of publishing it: the
        classifier may still send the cloud of an earlier test (it waits for its no-return points)."""
        before = len(self.received[topic])
        pub.publish(cloud)
        deadline = rospy.Time.now() + rospy.Duration(seconds)
        while True:
            out = [m for m in self.received[topic][before:] if m.header.stamp == cloud.header.stamp]
            if out or rospy.Time.now() > deadline:
                return out
            rospy.sleep(0.05)

    def header(self, secs):
        return Header(frame_id='odom', stamp=rospy.Time(secs))

    def logged(self, *parts, seconds=5.0):
        """True once a /rosout message contains every one of `parts`."""
        deadline = rospy.Time.now() + rospy.Duration(seconds)
        while True:
            if any(all(p in m.msg for p in parts) for m in self.log):
                return True
            if rospy.Time.now() > deadline:
                return False
            rospy.sleep(0.05)

    def levelled_cloud(self, xyz, label):
        cloud = np.zeros(xyz.shape[0], LEVELLED)
        for i, axis in enumerate('xyz'):
            cloud[axis] = xyz[:, i]
        cloud['label'] = label
        return cloud

    def test_0_configured_backend(self):
        expected = rospy.get_param('~search_backend')
        self.assertEqual(rospy.get_param('feature_extractor/search_backend'), expected)

    def test_1_wrong_layout_is_dropped(self):
        no_z = np.zeros(100, dtype=[('x', np.float32), ('y', np.float32)])
        self.assertEqual(self.publish_and_wait(self.levelled, array_to_cloud(no_z, self.header(1)),
                                               'points/features', 3.0), [])
        # The first problem is named (later ones fall within the 5 s throttle).
        self.assertTrue(self.logged('feature_extractor', 'points/levelled dropped', "field 'z' missing"),
                        [m.msg for m in self.log if 'feature_extractor' in m.msg])
        float64 = np.zeros(100, dtype=[('x', np.float64), ('y', np.float64), ('z', np.float64)])
        self.assertEqual(self.publish_and_wait(self.levelled, array_to_cloud(float64, self.header(2)),
                                               'points/features', 3.0), [])
        float_label = np.zeros(100, dtype=[('x', np.float32), ('y', np.float32), ('z', np.float32),
                                           ('label', np.float32)])
        self.assertEqual(self.publish_and_wait(self.levelled, array_to_cloud(float_label, self.header(2)),
                                               'points/features', 3.0), [])
        truncated = array_to_cloud(np.zeros(100, LEVELLED), self.header(2))
        truncated.data = truncated.data[:-16]
        self.assertEqual(self.publish_and_wait(self.levelled, truncated, 'points/features', 3.0), [])
        no_features = np.zeros(100, dtype=[('x', np.float32), ('y', np.float32), ('z', np.float32),
                                           ('valid', np.uint8)])
        self.assertEqual(self.publish_and_wait(self.features, array_to_cloud(no_features, self.header(3)),
                                               'points/classified', 3.0), [])

    def test_2_empty_cloud_gives_empty_output(self):
        out = self.publish_and_wait(self.levelled, array_to_cloud(np.zeros(0, LEVELLED), self.header(4)),
                                    'points/classified', 20.0)
        self.assertEqual(len(out), 1, 'no classified cloud for an empty levelled cloud')
        self.assertEqual(out[0].width * out[0].height, 0)
        self.assertTrue(self.logged('feature_extractor', 'has no points'))

    def test_3_non_finite_points_are_left_out(self):
        xyz = self.xyz[:3000].copy()
        xyz[::10, 1] = np.nan
        xyz[5::10, 2] = np.inf
        out = self.publish_and_wait(self.levelled, array_to_cloud(self.levelled_cloud(xyz, self.label[:3000]),
                                                                  self.header(5)), 'points/features', 20.0)
        self.assertEqual(len(out), 1, 'no feature cloud for a cloud with non-finite points')
        points = cloud_to_array(out[0], required=['x', 'y', 'z', 'valid', 'label'])
        keep = np.isfinite(xyz).all(axis=1) & (np.linalg.norm(xyz - self.centre, axis=1) < 12.0)
        self.assertEqual(points.shape[0], int(keep.sum()))
        np.testing.assert_array_equal(points['x'], xyz[keep, 0])
        np.testing.assert_array_equal(points['label'], self.label[:3000][keep])
        self.assertTrue(np.isfinite(points['y']).all() and np.isfinite(points['z']).all())
        self.assertTrue(self.logged('feature_extractor', 'non-finite coordinates'))
        # Nothing but non-finite points: an empty feature cloud.
        nan = np.full((50, 3), np.nan, np.float32)
        out = self.publish_and_wait(self.levelled, array_to_cloud(self.levelled_cloud(nan, 0), self.header(6)),
                                    'points/features', 20.0)
        self.assertEqual(len(out), 1)
        self.assertEqual(out[0].width * out[0].height, 0)

    def test_4_fixture_is_classified(self):
        cloud = self.levelled_cloud(self.xyz, self.label)
        out = self.publish_and_wait(self.levelled, array_to_cloud(cloud, self.header(7)), 'points/classified', 30.0)
        self.assertEqual(len(out), 1, 'no classified cloud for the fixture')
        self.assertEqual(out[0].header.frame_id, 'odom')
        # The feature cloud declares the configured features, the label and valid, as before PCL.
        features = [m for m in self.received['points/features'] if m.header.stamp == out[0].header.stamp][0]
        self.assertEqual([f.name for f in features.fields][:3], ['x', 'y', 'z'])
        self.assertEqual(sorted(f.name for f in features.fields[3:]),
                         sorted(rospy.get_param('feature_extractor/features') + ['label', 'valid']))
        points = cloud_to_array(out[0], required=['x', 'y', 'z', 'label'])
        within = np.linalg.norm(self.xyz - self.centre, axis=1) < 12.0
        self.assertEqual(points.shape[0], int(within.sum()))
        labels = points['label']
        self.assertTrue(np.isin(labels, [PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE,
                                         PointLabel.INDEFINITE]).all())
        # Order is kept, so the ground truth of the fixture lines up with the output.
        np.testing.assert_array_equal(points['x'], self.xyz[within, 0])
        truth = self.label[within]
        judged = np.isin(truth, [PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE]) & \
            (labels != PointLabel.INDEFINITE)
        self.assertGreater(judged.mean(), 0.5)
        self.assertGreater((labels[judged] == truth[judged]).mean(), 0.85)
        self.assertGreater((labels == PointLabel.NONTRAVERSABLE).sum(), 100)
        self.assertGreater((labels == PointLabel.TRAVERSABLE).sum(), 100)


if __name__ == '__main__':
    rospy.init_node('pipeline_check')
    rostest.rosrun('andabata_perception', 'pipeline_check', PipelineCheck)
