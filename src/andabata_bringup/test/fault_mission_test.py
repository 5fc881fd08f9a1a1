#!/usr/bin/env python3
"""Closed-loop mission with a fault schedule (issue 15): run_mission with `faults:=FILE`, the
sensor topics reaching the stack through fault_injector, and the mission bag recorded.

Parameters (private): world, mission, faults, time_limit [s sim], navigation (navigation.yaml,
for the proximity radius), and
- expect: reached (all waypoints, no contact, and the robot's true final position within the
  proximity radius of the last waypoint: a fault must not finish a mission early);
Times of the windows count from the fault schedule's origin (faults/origin in the bag: the
first nonzero cmd_vel with `start_on: cmd_vel`), as the schedule's own:
- stopped: list of [t0, t1] windows of sim time [s] in which the true speed stays under
  stopped_speed [m/s] (default 0.05): the robot is held while its data is missing (and it was
  driving in the second before each window);
- stops: list of [t0, t1]: the true speed falls under stopped_speed at some time in [t0, t1]
  (a node killed at t0 is back after a time the test cannot know: the robot must have stopped,
  not stayed stopped; driving in the second before t0);
- respawned: nodes that must have died and come back (metrics.json `respawns`);
- logged: texts that must be in the nodes' output (roslaunch.log): the errors naming bad input.
"""
import math
import os
import sys
import tempfile
import unittest

import rosbag
import rospy
import rostest
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402


# the sensor topics of the bag the checks read
SENSOR_RATES = (('ground_truth/odom', 'ground_truth'),)


def read_bag(bag_path):
    """(the fault schedule's origin [s] or None, {sensor topic: [messages]}) of the bag."""
    messages = {}
    origin = None
    wanted = ['faults/origin'] + [t for t, _ in SENSOR_RATES]
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, _ in bag.read_messages(topics=wanted + ['/' + t for t in wanted]):
            topic = topic.lstrip('/')
            if topic == 'faults/origin':
                origin = msg.data.to_sec()
            else:
                messages.setdefault(topic, []).append(msg)
    return origin, messages


def truth_track(messages, origin):
    """[(t [s] since the fault schedule's origin, x, y, speed [m/s])] of ground_truth/odom."""
    track = []
    for msg in messages:
        v = msg.twist.twist.linear
        track.append((msg.header.stamp.to_sec() - origin, msg.pose.pose.position.x,
                      msg.pose.pose.position.y, math.hypot(v.x, v.y)))
    return track


class FaultMission(unittest.TestCase):

    def test_outcome(self):
        world, mission = rospy.get_param('~world'), rospy.get_param('~mission')
        limit = float(rospy.get_param('~time_limit'))
        out = tempfile.mkdtemp(prefix='andabata_fault_')
        code, metrics, output = mission_runs.run_mission(
            ['--world', world, '--mission', mission, '--seed', '1', '--rtf', '0', '--sync',
             '--record', '--time-limit', str(limit), '--out', out,
             'faults:=%s' % rospy.get_param('~faults')])
        where = '\n(report in %s)\n%s' % (out, output[-3000:])
        self.assertIsNotNone(metrics, 'no metrics.json' + where)
        self.assertEqual(mission_runs.leftovers(out), [], 'processes left running' + where)
        self.assertEqual(metrics['collisions'], 0, where)
        self.assertEqual(rospy.get_param('~expect'), 'reached')
        self.assertEqual(code, 0, 'mission failed: %s%s' % (metrics['reason'], where))
        self.assertEqual(metrics['waypoints_reached'], metrics['waypoints_total'], where)
        for node in rospy.get_param('~respawned', []):
            self.assertIn(node, metrics['respawns'], 'not killed and respawned' + where)
        with open(os.path.join(out, 'roslaunch.log'), errors='replace') as f:
            console = f.read()
        for text in rospy.get_param('~logged', []):
            self.assertIn(text, console, 'not logged' + where)

        origin, messages = read_bag(os.path.join(out, 'mission.bag'))
        self.assertIsNotNone(origin, 'no faults/origin in the bag: the schedule never started'
                             + where)
        self.assertIn('ground_truth/odom', messages, 'no ground truth in the bag' + where)
        track = truth_track(messages['ground_truth/odom'], origin)
        with open(mission) as f:
            last = yaml.safe_load(f)['waypoints'][-1]
        radius = float(rospy.get_param('~navigation/waypoint_navigator/'
                                                     'proximity_radius'))
        _, x, y, _ = track[-1]
        self.assertLessEqual(math.hypot(x - last['east'], y - last['north']), radius + 0.5,
                             'the mission ended away from its last waypoint' + where)
        slow = float(rospy.get_param('~stopped_speed', 0.05))
        for t0, t1 in rospy.get_param('~stopped', []) + rospy.get_param('~stops', []):
            # driving just before, or the window proves nothing
            self.assertTrue([v for t, _, _, v in track if t0 - 1.5 <= t <= t0 - 0.5 and v > 0.1],
                            'not driving before [%g, %g] s%s' % (t0, t1, where))
        for t0, t1 in rospy.get_param('~stops', []):
            self.assertTrue([v for t, _, _, v in track if t0 <= t <= t1 and v <= slow],
                            'did not stop in [%g, %g] s%s' % (t0, t1, where))
        for t0, t1 in rospy.get_param('~stopped', []):
            fast = [(round(t, 2), round(v, 2)) for t, _, _, v in track if t0 <= t <= t1 and v > slow]
            self.assertEqual(fast, [], 'moving in [%g, %g] s while its data was missing%s'
                             % (t0, t1, where))


if __name__ == '__main__':
    rospy.init_node('fault_mission_test')
    rostest.rosrun('andabata_bringup', 'fault_mission', FaultMission)
