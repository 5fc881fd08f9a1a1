#!/usr/bin/env python3
"""fault_injector relays faults/in/T to T and applies its schedule in sim time."""
import math
import time
import unittest

import rosnode
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus

STEP = 0.01   # [s] of sim time per clock tick


class FaultInjector(unittest.TestCase):

    def test_schedule(self):
        fixes, imus = [], []   # (sim time received [s], message)
        rospy.Subscriber('gps/fix', NavSatFix, lambda m: fixes.append((rospy.Time.now(), m)))
        rospy.Subscriber('imu/data', Imu, lambda m: imus.append((rospy.Time.now(), m)))
        clock = rospy.Publisher('/clock', Clock, queue_size=10)
        fix_pub = rospy.Publisher('faults/in/gps/fix', NavSatFix, queue_size=10)
        imu_pub = rospy.Publisher('faults/in/imu/data', Imu, queue_size=10)
        deadline = time.monotonic() + 240.0   # generous: nodes start slowly on a loaded machine
        while (fix_pub.get_num_connections() == 0 or imu_pub.get_num_connections() == 0
               or '/victim' not in rosnode.get_node_names()):
            self.assertLess(time.monotonic(), deadline, 'fault_injector or victim not up')
            time.sleep(0.1)
        t = 0.0
        for k in range(1, 601):          # 6 s of sim time, ~3x slower than real time
            t = k * STEP
            stamp = rospy.Time.from_sec(t)
            clock.publish(Clock(clock=stamp))
            if k % 10 == 0:              # 10 Hz, stamped with the time sent
                fix_pub.publish(NavSatFix(header=rospy.Header(stamp=stamp),
                                          status=NavSatStatus(status=NavSatStatus.STATUS_FIX),
                                          latitude=36.7, longitude=-4.4, altitude=10.0))
                imu_pub.publish(Imu(header=rospy.Header(stamp=stamp)))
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


if __name__ == '__main__':
    rospy.init_node('fault_injector_test')
    rostest.rosrun('andabata_bringup', 'fault_injector', FaultInjector)
