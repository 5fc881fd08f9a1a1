#!/usr/bin/env python3
"""Checks points/no_return, points/range_image and points/classified in the puddle world.

~puddle [x, y, radius] (m, world = odom frame through the ground-truth relay), ~margin (m):
every no-return point lies within radius + margin of the centre, ~scans half turns in a row
have points inside the puddle, each no-return cloud has the stamp of a levelled cloud, and
points/classified of that stamp ends with the same points labelled NO_RETURN."""
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from andabata_msgs.msg import PointLabel
from sensor_msgs.msg import Image, PointCloud2

from andabata_msgs.cloud_arrays import cloud_to_array


class NoReturnCheck(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.received = {'points/no_return': [], 'points/levelled': [], 'points/classified': [],
                        'points/range_image': []}
        for topic in ('points/no_return', 'points/levelled', 'points/classified'):
            rospy.Subscriber(topic, PointCloud2, cls.store, callback_args=topic, queue_size=10,
                             buff_size=1 << 24)
        rospy.Subscriber('points/range_image', Image, cls.store, callback_args='points/range_image',
                         queue_size=10, buff_size=1 << 24)

    @classmethod
    def store(cls, msg, topic):
        if topic in ('points/levelled', 'points/range_image'):
            msg = (msg.header.stamp, msg.header.frame_id, msg.height, msg.width,
                   getattr(msg, 'encoding', None))  # keep only what is checked
        with cls.lock:
            cls.received[topic].append(msg)

    def test_no_return_points_in_the_puddle_only(self):
        cx, cy, radius = rospy.get_param('~puddle')
        margin = rospy.get_param('~margin')
        scans = rospy.get_param('~scans')
        deadline = time.monotonic() + rospy.get_param('~wait')  # wall time: generous on a loaded machine
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                done = len(self.received['points/classified']) >= scans + 1 and \
                    len(self.received['points/no_return']) >= scans + 1
            if done:
                break
            time.sleep(0.2)
        with self.lock:
            received = {k: list(v) for k, v in self.received.items()}
        no_return = received['points/no_return']
        self.assertGreaterEqual(len(no_return), scans, 'too few clouds on points/no_return')
        levelled = {stamp: frame for stamp, frame, _, _, _ in received['points/levelled']}
        inside_counts = []
        for cloud in no_return:
            self.assertEqual(cloud.header.frame_id, 'odom')
            self.assertIn(cloud.header.stamp, levelled, 'points/no_return without a levelled cloud of its stamp')
            pts = cloud_to_array(cloud, required=['x', 'y', 'z', 'label'])
            self.assertTrue((pts['label'] == PointLabel.NO_RETURN).all())
            dist = np.hypot(pts['x'] - cx, pts['y'] - cy)
            outside = pts[dist > radius + margin]
            self.assertEqual(outside.shape[0], 0, 'no-return points outside the puddle: %s'
                             % outside[['x', 'y', 'z']][:5])
            self.assertTrue((np.abs(pts['z']) < 0.2).all(), 'no-return points off the flat ground')
            inside_counts.append(int((dist <= radius).sum()))
        rospy.loginfo('no-return points inside the puddle per half turn: %s', inside_counts)
        self.assertGreaterEqual(min(inside_counts), 200, 'puddle missed in a half turn: %s' % inside_counts)

        # points/classified of the same stamp ends with those points as NO_RETURN.
        by_stamp = {c.header.stamp: c for c in no_return}
        merged = 0
        for cloud in received['points/classified']:
            if cloud.header.stamp not in by_stamp:
                continue
            pts = cloud_to_array(cloud, required=['x', 'y', 'z', 'label'])
            expected = cloud_to_array(by_stamp[cloud.header.stamp], required=['x', 'y', 'z'])
            n = expected.shape[0]
            self.assertGreater(n, 0)
            self.assertEqual(int((pts['label'] == PointLabel.NO_RETURN).sum()), n)
            self.assertTrue((pts['label'][-n:] == PointLabel.NO_RETURN).all())
            self.assertTrue(np.allclose(pts['x'][-n:], expected['x']))
            merged += 1
        self.assertGreaterEqual(merged, scans - 1, 'classified clouds with their no-return points')

        # The range image of every half turn: rows = 2D scans, columns = beams, 32FC1, same stamp.
        images = received['points/range_image']
        self.assertGreaterEqual(len(images), scans - 1)
        for stamp, frame, height, width, encoding in images:
            self.assertEqual((frame, encoding, width), ('odom', '32FC1', 1081))
            self.assertTrue(100 <= height <= 140, 'range image of %d rows' % height)
            self.assertIn(stamp, levelled)


if __name__ == '__main__':
    rospy.init_node('no_return_check')
    rostest.rosrun('andabata_perception', 'no_return_check', NoReturnCheck)
