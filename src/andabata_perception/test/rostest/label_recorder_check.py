#!/usr/bin/env python3
"""label_recorder on synthetic clouds: robot at (10, 0) in TF; bad pairs are skipped (nothing
written), a good pair is counted per distance band."""
import json
import os
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from andabata_msgs.msg import PointLabel
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

from andabata_msgs.cloud_arrays import CLASSIFIED, array_to_cloud

T, N = PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE


def cloud(xy, labels, stamp, with_labels=True):
    """A cloud in CLASSIFIED's layout at z = 0, or its x, y, z alone (no labels)."""
    a = np.zeros(len(xy), CLASSIFIED)
    a['x'], a['y'] = np.asarray(xy)[:, 0], np.asarray(xy)[:, 1]
    a['label'] = labels
    return array_to_cloud(a if with_labels else a[['x', 'y', 'z']],
                          Header(frame_id='odom', stamp=stamp))


class LabelRecorderCheck(unittest.TestCase):

    def test_counts_and_bad_input(self):
        output = rospy.get_param('label_recorder/output')
        if os.path.exists(output):
            os.remove(output)
        features = rospy.Publisher('points/features', PointCloud2, queue_size=5)
        classified = rospy.Publisher('points/classified', PointCloud2, queue_size=5)
        tf = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.frame_id, t.child_frame_id = 'odom', 'base_link'
        t.header.stamp = rospy.Time(0)
        t.transform.translation.x = 10.0
        t.transform.rotation.w = 1.0
        tf.sendTransform(t)
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while rospy.Time.now() < deadline and (features.get_num_connections() < 1 or
                                               classified.get_num_connections() < 1):
            rospy.sleep(0.1)
        xy = [[11.0, 0.0], [13.0, 0.0], [15.0, 0.0], [10.0, 7.0]]
        truth, pred = [T, T, N, N], [N, T, T, N]
        # No label on points/features (publish_labels off), then other points: both skipped.
        s1, s2, s3 = rospy.Time(1.0), rospy.Time(2.0), rospy.Time(10.0)
        features.publish(cloud(xy, truth, s1, with_labels=False))
        rospy.sleep(0.2)
        classified.publish(cloud(xy, pred, s1))
        features.publish(cloud(xy, truth, s2))
        rospy.sleep(0.2)
        classified.publish(cloud(xy[::-1], pred, s2))
        rospy.sleep(1.0)
        self.assertFalse(os.path.exists(output))
        # The good pair, again with new stamps until counted (a loaded machine may deliver the
        # classified cloud before its feature cloud: that pair is skipped).
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        k = 0
        while rospy.Time.now() < deadline and not os.path.exists(output):
            stamp = s3 + rospy.Duration(k)
            features.publish(cloud(xy, truth, stamp))
            rospy.sleep(0.3)
            classified.publish(cloud(xy + [[0.0, 0.0]], pred + [T], stamp))  # appended points are fine
            rospy.sleep(0.7)
            k += 1
        with open(output) as f:
            d = json.load(f)
        n = d['clouds']
        self.assertGreaterEqual(n, 1)
        self.assertEqual(d['counts']['ground'], [n, n, 0, 0, 0])
        self.assertEqual(d['counts']['ground_red'], [n, 0, 0, 0, 0])
        self.assertEqual(d['counts']['obstacle'], [0, 0, n, n, 0])
        self.assertEqual(d['counts']['obstacle_green'], [0, 0, n, 0, 0])

if __name__ == '__main__':
    rospy.init_node('label_recorder_check')
    rostest.rosrun('andabata_perception', 'label_recorder', LabelRecorderCheck)
