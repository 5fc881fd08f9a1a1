#!/usr/bin/env python3
"""A polar map published through a real master arrives intact."""
import unittest

import rospy
import rostest
from andabata_msgs.msg import PolarTraversabilityMap


class MasterRoundTrip(unittest.TestCase):

    def test_map_crosses_the_master(self):
        received = []
        rospy.Subscriber('traversability_map', PolarTraversabilityMap, received.append)
        pub = rospy.Publisher('traversability_map', PolarTraversabilityMap, queue_size=1,
                              latch=True)
        labels = [PolarTraversabilityMap.TRAVERSABLE] * (32 * 9)
        pub.publish(PolarTraversabilityMap(scan_id=3, num_sectors=32, labels=labels))
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        while not received and rospy.Time.now() < deadline and not rospy.is_shutdown():
            rospy.sleep(0.05)
        self.assertTrue(received, 'no map received through the master')
        self.assertEqual(received[0].scan_id, 3)
        self.assertEqual(list(bytearray(received[0].labels)), labels)


if __name__ == '__main__':
    rospy.init_node('master_roundtrip_test')
    rostest.rosrun('andabata_bringup', 'master_roundtrip', MasterRoundTrip)
