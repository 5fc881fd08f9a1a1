#!/usr/bin/env python3
"""The busy machine (issue 15): the asynchronous simulator at real time while a busy loop runs on
each core (children of this test, killed at its end). The robot may be slower, but whenever it
is commanded to move (cmd_vel nonzero in the bag), the newest IMU heading, scan, map and odom
the recorder had received are within the ages the stack's watchdogs allow (navigation.yaml:
steering imu_timeout, near_field/scan_timeout, map_timeout; reactive_navigator odom_timeout),
plus LAG; the mission is reached without contact.

Parameters (private): world, mission, time_limit [s sim], navigation (navigation.yaml).
"""
import bisect
import itertools
import math
import os
import subprocess
import sys
import tempfile
import unittest

import rosbag
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402

# [s] sim: the recorder receives cmd_vel a little after the steering sent it, so the newest
# data it had then may look this much older than the data the steering used
LAG = 0.1


def stale_commands(bag_path, limits):
    """(moving commands, {topic: [(bag time [s], age [s]) of each moving command whose newest
    data on topic was older than limits[topic]]}) of the mission bag."""
    received = {t: ([], []) for t in limits}   # topic -> (bag times, header stamps) [s]
    commands = []
    with rosbag.Bag(bag_path) as bag:
        names = list(limits) + ['cmd_vel']
        for topic, msg, t in bag.read_messages(topics=names + ['/' + n for n in names]):
            topic = topic.lstrip('/')
            if topic == 'cmd_vel':
                if abs(msg.linear.x) > 0.0 or abs(msg.angular.z) > 0.0:
                    commands.append(t.to_sec())
            else:
                received[topic][0].append(t.to_sec())
                received[topic][1].append(msg.header.stamp.to_sec())
    newest = {t: list(itertools.accumulate(s, max)) for t, (_, s) in received.items()}
    stale = {t: [] for t in limits}
    for t in commands:
        for topic, (times, _) in received.items():
            k = bisect.bisect_right(times, t)
            age = t - newest[topic][k - 1] if k else math.inf
            if abs(age) > limits[topic]:
                stale[topic].append((round(t, 3), round(age, 3)))
    return len(commands), stale


class BusyMachine(unittest.TestCase):

    def test_never_drives_on_stale_data(self):
        nav = rospy.get_param('~navigation')
        steering = nav['steering_node']
        limits = {'imu/data': steering['imu_timeout'] + LAG,
                  'scan': steering['near_field']['scan_timeout'] + LAG,
                  'motion_direction': steering['map_timeout'] + LAG,
                  'odom': nav['reactive_navigator']['odom_timeout'] + LAG}
        out = tempfile.mkdtemp(prefix='andabata_busy_')
        loops = [subprocess.Popen(['/usr/bin/python3', '-c', 'while 1: pass'])
                 for _ in range(os.cpu_count() or 2)]
        try:
            code, metrics, output = mission_runs.run_mission(
                ['--world', rospy.get_param('~world'), '--mission', rospy.get_param('~mission'),
                 '--seed', '1', '--rtf', '1', '--record', '--out', out,
                 '--time-limit', str(rospy.get_param('~time_limit'))], timeout=1500)
            busy = [p.poll() is None for p in loops]
        finally:
            for p in loops:
                p.kill()
                p.wait()
        where = '\n(report in %s)\n%s' % (out, output[-3000:])
        self.assertEqual(busy, [True] * len(loops), 'a busy loop ended early')
        self.assertIsNotNone(metrics, 'no metrics.json' + where)
        self.assertEqual(mission_runs.leftovers(out), [], 'processes left running' + where)
        self.assertEqual(metrics['collisions'], 0, where)
        self.assertEqual(code, 0, 'mission failed: %s%s' % (metrics['reason'], where))
        moving, stale = stale_commands(os.path.join(out, 'mission.bag'), limits)
        print('busy machine: %d moving commands, rtf %s, %.1f s sim; stale: %s'
              % (moving, metrics['rtf'], metrics['duration_s'],
                 {t: len(s) for t, s in stale.items()}))
        self.assertGreater(moving, 100, 'the robot was hardly commanded to move' + where)
        for topic, bad in stale.items():
            self.assertEqual(bad, [], 'moving on %s older than %.2f s (bag time, age)%s'
                             % (topic, limits[topic], where))


if __name__ == '__main__':
    rospy.init_node('fault_busy_machine_test')
    rostest.rosrun('andabata_bringup', 'fault_busy_machine', BusyMachine)
