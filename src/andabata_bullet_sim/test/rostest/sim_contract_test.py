#!/usr/bin/env python3
"""Topics, types, frames and rates of the simulator on sim time; labels; the watchdog."""
import math
import time
import unittest

import rospy
import rostest
from andabata_msgs.msg import ScanLabels
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, LaserScan, MagneticField, NavSatFix


class SimContract(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.msgs = {k: [] for k in ('scan', 'joint_states', 'imu', 'mag', 'gps', 'gt', 'labels')}
        topics = [('scan', LaserScan, 'scan'), ('joint_states', JointState, 'joint_states'),
                  ('imu/data', Imu, 'imu'), ('imu/mag', MagneticField, 'mag'),
                  ('gps/fix', NavSatFix, 'gps'),
                  ('ground_truth/odom', Odometry, 'gt'), ('ground_truth/scan_labels', ScanLabels, 'labels')]
        for topic, typ, key in topics:
            rospy.Subscriber(topic, typ, cls.msgs[key].append, queue_size=1000)
        cls.clock = []
        rospy.wait_for_message('/clock', Clock, timeout=60)
        rospy.Subscriber('/clock', Clock, lambda m: cls.clock.append(m.clock.to_sec()),
                         queue_size=1000)
        t0 = rospy.Time.now()
        while rospy.Time.now() - t0 < rospy.Duration(5.0) and not rospy.is_shutdown():
            rospy.sleep(0.1)
        cls.window = (t0, rospy.Time.now())

    def rate(self, key):
        stamps = [m.header.stamp.to_sec() for m in self.msgs[key]]
        stamps = [t for t in stamps if stamps[0] + 1.0 <= t <= stamps[-1] - 0.5]
        return (len(stamps) - 1) / (stamps[-1] - stamps[0])

    def test_rates_on_sim_time(self):
        self.assertAlmostEqual(self.rate('scan'), 40.0, delta=2.0)
        self.assertGreaterEqual(self.rate('joint_states'), 95.0)
        self.assertAlmostEqual(self.rate('imu'), 50.0, delta=3.0)
        self.assertAlmostEqual(self.rate('mag'), 50.0, delta=3.0)
        self.assertGreaterEqual(len(self.msgs['gps']), 2)
        # /clock at 50 Hz: in steps of 20 ms (rospy's own /clock queue of 1 may skip some)
        steps = [b - a for a, b in zip(self.clock, self.clock[1:])]
        self.assertAlmostEqual(min(steps), 0.02, delta=1e-6)
        self.assertTrue(all(abs(d / 0.02 - round(d / 0.02)) < 1e-3 for d in steps), steps)

    def test_frames_and_contents(self):
        s = self.msgs['scan'][-1]
        self.assertEqual(s.header.frame_id, 'laser_link')
        self.assertEqual(len(s.ranges), 1081)
        self.assertAlmostEqual(s.angle_increment, math.radians(0.25), places=6)
        self.assertGreater(s.time_increment, 0.0)
        self.assertTrue(any(math.isinf(r) for r in s.ranges))
        self.assertTrue(any(0.7 < r < 15.0 for r in s.ranges))
        self.assertEqual(self.msgs['imu'][-1].header.frame_id, 'imu_link')
        self.assertEqual(self.msgs['gps'][-1].header.frame_id, 'gps_link')
        m = self.msgs['mag'][-1]
        self.assertEqual(m.header.frame_id, 'imu_link')
        f = m.magnetic_field
        self.assertTrue(20e-6 < math.sqrt(f.x ** 2 + f.y ** 2 + f.z ** 2) < 70e-6)  # tesla
        gt = self.msgs['gt'][-1]
        self.assertEqual((gt.header.frame_id, gt.child_frame_id), ('world', 'base_link'))
        js = self.msgs['joint_states'][-1]
        for name in ('laser_rotation', 'front_left_wheel', 'rear_right_wheel', 'front_left_suspension'):
            self.assertIn(name, js.name)

    def test_labels_line_up_with_scans(self):
        scan_list, label_list = list(self.msgs['scan']), list(self.msgs['labels'])
        scans = {m.header.stamp.to_nsec(): m for m in scan_list}
        labels = {m.header.stamp.to_nsec(): m for m in label_list}
        # both streams are still arriving: compare where both snapshots overlap
        lo = max(min(scans), min(labels))
        hi = min(max(scans), max(labels))
        window = [t for t in labels if lo <= t <= hi]
        self.assertGreater(len(window), 50)
        self.assertEqual(sorted(window), sorted(t for t in scans if lo <= t <= hi))
        for t in window:
            s, lab = scans[t], labels[t]
            self.assertEqual(lab.header.frame_id, s.header.frame_id)
            self.assertEqual(len(lab.labels), len(s.ranges))
            self.assertEqual(len(lab.object_classes), len(s.ranges))
            for r, label in zip(s.ranges, bytearray(lab.labels)):
                self.assertEqual(label == 0, not math.isfinite(r))

    def test_watchdog_stops_the_robot(self):
        pub = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        speed = []
        rospy.Subscriber('ground_truth/odom', Odometry, lambda m: speed.append(m.twist.twist.linear.x))
        deadline = time.monotonic() + 30.0  # wall: the simulator may run far ahead meanwhile
        while pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        t0 = rospy.Time.now()
        rate = rospy.Rate(20)
        while rospy.Time.now() - t0 < rospy.Duration(3.0) and not rospy.is_shutdown():
            msg = Twist()
            msg.linear.x = 0.3
            pub.publish(msg)
            rate.sleep()
        self.assertGreater(max(speed[-20:]), 0.2)
        rospy.sleep(2.0)  # no cmd_vel: the driver's watchdog (sim.yaml cmd_timeout) stops the robot
        self.assertLess(abs(speed[-1]), 0.03)


if __name__ == '__main__':
    rospy.init_node('sim_contract_test')
    rostest.rosrun('andabata_bullet_sim', 'sim_contract', SimContract)
