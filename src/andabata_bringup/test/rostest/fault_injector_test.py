#!/usr/bin/env python3
"""fault_injector relays faults/in/T to T and applies its schedule in sim time, counted from
the first clock (fault_injector) or from the first nonzero cmd_vel (motion/fault_injector)."""
import math
import time
import unittest

import rosnode
import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus
from std_msgs.msg import Time

STEP = 0.01   # [s] of sim time per clock tick


class FaultInjector(unittest.TestCase):

    def test_schedule(self):
        fixes, imus, moved = [], [], []   # (sim time received [s], message)
        origins = {}
        rospy.Subscriber('gps/fix', NavSatFix, lambda m: fixes.append((rospy.Time.now(), m)))
        rospy.Subscriber('imu/data', Imu, lambda m: imus.append((rospy.Time.now(), m)))
        rospy.Subscriber('motion/gps/fix', NavSatFix, lambda m: moved.append(m))
        for ns in ('', 'motion/'):
            rospy.Subscriber(ns + 'faults/origin', Time,
                             lambda m, ns=ns: origins.setdefault(ns, m.data.to_sec()))
        clock = rospy.Publisher('/clock', Clock, queue_size=10)
        fix_pub = rospy.Publisher('faults/in/gps/fix', NavSatFix, queue_size=10)
        imu_pub = rospy.Publisher('faults/in/imu/data', Imu, queue_size=10)
        moved_pub = rospy.Publisher('motion/faults/in/gps/fix', NavSatFix, queue_size=10)
        cmd_pub = rospy.Publisher('motion/cmd_vel', Twist, queue_size=10)
        deadline = time.monotonic() + 240.0   # generous: nodes start slowly on a loaded machine
        while (fix_pub.get_num_connections() == 0 or imu_pub.get_num_connections() == 0
               or moved_pub.get_num_connections() == 0 or cmd_pub.get_num_connections() == 0
               or '/victim' not in rosnode.get_node_names()):
            self.assertLess(time.monotonic(), deadline, 'fault_injector or victim not up')
            time.sleep(0.1)
        t = 0.0
        for k in range(1, 601):          # 6 s of sim time, ~3x slower than real time
            t = k * STEP
            stamp = rospy.Time.from_sec(t)
            clock.publish(Clock(clock=stamp))
            if k % 10 == 0:              # 10 Hz, stamped with the time sent
                fix = NavSatFix(header=rospy.Header(stamp=stamp),
                                status=NavSatStatus(status=NavSatStatus.STATUS_FIX),
                                latitude=36.7, longitude=-4.4, altitude=10.0)
                fix_pub.publish(fix)
                moved_pub.publish(fix)
                imu_pub.publish(Imu(header=rospy.Header(stamp=stamp)))
                cmd = Twist()            # at rest until 2 s, then driving
                cmd.linear.x = 0.3 if t >= 1.995 else 0.0
                cmd_pub.publish(cmd)
            time.sleep(0.03)
        time.sleep(1.0)
        # The injector counts from the first clock it saw (0.01 s): windows are within a tick.
        sent = [m.header.stamp.to_sec() for _, m in fixes]
        self.assertTrue(sent, 'no gps/fix relayed')
        self.assertFalse([s for s in sent if 1.05 <= s <= 1.95], 'gps/fix not dropped in [1, 2) s')
        self.assertTrue([s for s in sent if s < 1.0] and [s for s in sent if 2.05 <= s < 3.0])
        for _, m in fixes:
            s = m.header.stamp.to_sec()
            if 3.05 <= s <= 3.95:
                self.assertEqual(m.latitude, 91.0)
                self.assertTrue(math.isnan(m.altitude))
            elif s < 2.95 or s > 4.05:
                self.assertEqual((m.latitude, m.altitude), (36.7, 10.0))
        late = [(rx.to_sec() - m.header.stamp.to_sec()) for rx, m in imus
                if 1.05 <= m.header.stamp.to_sec() <= 2.95]
        self.assertTrue(late and min(late) >= 0.45, 'imu/data not delayed 0.5 s: %s' % late[:5])
        prompt = [(rx.to_sec() - m.header.stamp.to_sec()) for rx, m in imus
                  if m.header.stamp.to_sec() >= 3.6]
        self.assertTrue(prompt and max(prompt) < 0.2, 'imu/data still delayed: %s' % prompt[:5])
        self.assertNotIn('/victim', rosnode.get_node_names(), 'the victim was not killed')
        # motion/: counted from the first nonzero cmd_vel (2 s), dropped 1 s later for 1 s
        self.assertAlmostEqual(origins.get('', -1.0), STEP, delta=0.015)
        self.assertAlmostEqual(origins.get('motion/', -1.0), 2.0, delta=0.05)
        sent = [m.header.stamp.to_sec() for m in moved]
        self.assertTrue([s for s in sent if 1.05 <= s <= 2.95], 'dropped before its origin')
        self.assertFalse([s for s in sent if 3.05 <= s <= 3.95], 'motion/gps/fix not dropped')
        self.assertTrue([s for s in sent if s >= 4.05], 'motion/gps/fix not relayed after')


if __name__ == '__main__':
    rospy.init_node('fault_injector_test')
    rostest.rosrun('andabata_bringup', 'fault_injector', FaultInjector)
