#!/usr/bin/env python3
"""Checks points/levelled from the scan_assembler fed by synthetic_scanner.py.

~expect_clouds true: clouds arrive in odom, flat within 5 cm although the robot is tilted,
with a label field when ~expect_labels. false: no cloud at all (TF missing), node alive."""
import unittest

import numpy as np
import rosnode
import rospy
import rostest
from andabata_msgs.msg import PointLabel
from sensor_msgs.msg import PointCloud2

from andabata_perception.cloud_arrays import cloud_to_array


class AssemblerCheck(unittest.TestCase):

    def setUp(self):
        self.clouds = []
        rospy.Subscriber('points/levelled', PointCloud2, self.clouds.append)

    def wait(self, seconds, enough):
        deadline = rospy.Time.now() + rospy.Duration(seconds)
        while rospy.Time.now() < deadline and not rospy.is_shutdown() and len(self.clouds) < enough:
            rospy.sleep(0.1)

    def test_levelled_clouds(self):
        if not rospy.get_param('~expect_clouds'):
            self.wait(8.0, 1)
            self.assertEqual(len(self.clouds), 0, 'a cloud was published although TF odom->base_link is missing')
            self.assertTrue(rosnode.rosnode_ping('/scan_assembler', max_count=1), 'scan_assembler died')
            return
        self.wait(30.0, 2)
        self.assertGreaterEqual(len(self.clouds), 2, 'fewer than two clouds on points/levelled')
        for cloud in self.clouds:
            self.assertEqual(cloud.header.frame_id, 'odom')
            points = cloud_to_array(cloud, required=['x', 'y', 'z'])
            self.assertGreater(points.shape[0], 10000)  # 40 scans x ~540 ground returns
            self.assertLess(np.abs(points['z']).max(), 0.05)
            self.assertTrue(np.isfinite(points['x']).all())
            if rospy.get_param('~expect_labels'):
                self.assertIn('label', points.dtype.names)
                self.assertTrue((points['label'] == PointLabel.TRAVERSABLE).all())
            else:
                self.assertNotIn('label', points.dtype.names)
        # One cloud per half turn: stamps about one half-turn period apart.
        stamps = [c.header.stamp.to_sec() for c in self.clouds]
        self.assertAlmostEqual(stamps[1] - stamps[0], rospy.get_param('~half_turn_period'), delta=0.2)


if __name__ == '__main__':
    rospy.init_node('assembler_check')
    rostest.rosrun('andabata_perception', 'assembler_check', AssemblerCheck)
