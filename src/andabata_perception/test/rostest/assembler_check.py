#!/usr/bin/env python3
"""Checks points/levelled (and points/no_return, points/range_image) from the scan_assembler
fed by synthetic_scanner.py.

~expect_clouds true: clouds arrive in odom, flat within 5 cm although the robot is tilted,
with a label field when ~expect_labels; each has a no-return cloud and a range image (32FC1,
1081 columns, at most ~max_rows rows) of its stamp. With ~puddle [x, y, radius]: no-return
points inside it, none beyond ~margin of it. ~expect_errors: substrings that must appear in
the scan_assembler's log (bad input named), and one of them in a WARN of its status on
/diagnostics. false: no cloud at all (TF missing), node alive."""
import threading
import time
import unittest

import numpy as np
import rosnode
import rospy
import rostest
from andabata_msgs.msg import PointLabel
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Image, PointCloud2

from andabata_msgs.cloud_arrays import cloud_to_array


class AssemblerCheck(unittest.TestCase):

    def setUp(self):
        self.lock = threading.Lock()
        self.clouds, self.no_return, self.images, self.log = [], [], [], []
        self.statuses = []   # scan_assembler's own status on /diagnostics
        rospy.Subscriber('/diagnostics', DiagnosticArray, lambda msg: self.store(
            [s for s in msg.status if s.name == 'scan_assembler: assembly'], self.statuses))
        rospy.Subscriber('points/levelled', PointCloud2, self.store, callback_args=self.clouds)
        rospy.Subscriber('points/no_return', PointCloud2, self.store, callback_args=self.no_return)
        rospy.Subscriber('points/range_image', Image, self.store, callback_args=self.images)
        rospy.Subscriber('/rosout', Log, self.store, callback_args=self.log)

    def store(self, msg, into):
        with self.lock:
            into.extend(msg) if isinstance(msg, list) else into.append(msg)

    def wait(self, seconds, enough):
        deadline = time.monotonic() + seconds  # wall time: generous on a loaded machine
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if len(self.clouds) >= enough:
                    return
            time.sleep(0.1)

    def check_diagnostics(self, expected):
        """scan_assembler reports on /diagnostics; a WARN names one of `expected` (dropped scans),
        in the update after the drop: waits for it."""
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            with self.lock:
                warned = [st.message for st in self.statuses if st.level == DiagnosticStatus.WARN]
                seen = bool(self.statuses)
            if seen and (not expected or any(e in m for m in warned for e in expected)):
                break
            time.sleep(0.2)
        self.assertTrue(seen, 'no scan_assembler status on /diagnostics')
        if expected:
            self.assertTrue(any(e in m for m in warned for e in expected),
                            'no WARN on /diagnostics names a dropped scan: %s' % warned[-5:])

    def test_levelled_clouds(self):
        if not rospy.get_param('~expect_clouds'):
            self.wait(8.0, 1)
            self.assertEqual(len(self.clouds), 0, 'a cloud was published although TF odom->base_link is missing')
            self.assertTrue(rosnode.rosnode_ping('/scan_assembler', max_count=1), 'scan_assembler died')
            self.check_diagnostics(['no TF odom -> '])
            return
        self.wait(60.0, rospy.get_param('~clouds', 2))
        time.sleep(0.5)  # the range image follows its cloud
        with self.lock:
            clouds, no_return, images = list(self.clouds), list(self.no_return), list(self.images)
            log = [m.msg for m in self.log if m.name == '/scan_assembler']
        self.assertGreaterEqual(len(clouds), rospy.get_param('~clouds', 2), 'too few clouds on points/levelled')
        for cloud in clouds:
            self.assertEqual(cloud.header.frame_id, 'odom')
            points = cloud_to_array(cloud, required=['x', 'y', 'z'])
            # >= min_scans (20) 2D scans of 250-540 ground returns (scans lost to TF at start-up)
            self.assertGreater(points.shape[0], rospy.get_param('~min_points', 5000))
            self.assertLess(np.abs(points['z']).max(), 0.05)
            self.assertTrue(np.isfinite(points['x']).all())
            if rospy.get_param('~expect_labels'):
                self.assertIn('label', points.dtype.names)
                self.assertTrue((points['label'] == PointLabel.TRAVERSABLE).all())
            else:
                self.assertNotIn('label', points.dtype.names)
        # One cloud per half turn: stamps about one half-turn period apart.
        stamps = [c.header.stamp.to_sec() for c in clouds]
        self.assertAlmostEqual(stamps[-1] - stamps[-2], rospy.get_param('~half_turn_period'), delta=0.2)

        # No-return points: one cloud per levelled cloud, same stamp; in the puddle only.
        by_stamp = {c.header.stamp: c for c in no_return}
        puddle = rospy.get_param('~puddle', None)
        for cloud in clouds:
            self.assertIn(cloud.header.stamp, by_stamp, 'no points/no_return of the stamp of a levelled cloud')
            pts = cloud_to_array(by_stamp[cloud.header.stamp], required=['x', 'y', 'z', 'label'])
            self.assertTrue((pts['label'] == PointLabel.NO_RETURN).all())
            if puddle is None:
                self.assertEqual(pts.shape[0], 0, 'no-return points on dry flat ground')
                continue
            dist = np.hypot(pts['x'] - puddle[0], pts['y'] - puddle[1])
            self.assertGreater(int((dist <= puddle[2]).sum()), 100, 'puddle not found')
            self.assertTrue((dist <= puddle[2] + rospy.get_param('~margin')).all(), 'no-return points off the puddle')
            self.assertLess(np.abs(pts['z']).max(), 0.05)

        # The range image of each half turn: rows = 2D scans taken, columns = beams, NaN = none.
        levelled = {c.header.stamp: c.width * c.height for c in clouds}
        images = [i for i in images if i.header.stamp in levelled]
        self.assertGreaterEqual(len(images), len(clouds) - 1)
        for image in images:
            self.assertEqual((image.encoding, image.width, image.header.frame_id), ('32FC1', 1081, 'odom'))
            self.assertTrue(rospy.get_param('~min_rows', 20) <= image.height <= rospy.get_param('~max_rows', 45),
                            'range image of %d rows' % image.height)
            ranges = np.frombuffer(bytes(image.data), dtype=np.float32).reshape(image.height, image.width)
            self.assertTrue(np.isnan(ranges[:, 540]).all(), 'the upward beam returned')
            # every valid range is one point of the cloud
            self.assertEqual(int(np.isfinite(ranges).sum()), levelled[image.header.stamp])

        expected_errors = rospy.get_param('~expect_errors', [])
        for expected in expected_errors:
            self.assertTrue(any(expected in m for m in log), 'no log of the scan_assembler says %r: %s'
                            % (expected, log[-10:]))
        self.check_diagnostics(expected_errors)
        self.assertTrue(rosnode.rosnode_ping('/scan_assembler', max_count=1), 'scan_assembler died')


if __name__ == '__main__':
    rospy.init_node('assembler_check')
    rostest.rosrun('andabata_perception', 'assembler_check', AssemblerCheck)
