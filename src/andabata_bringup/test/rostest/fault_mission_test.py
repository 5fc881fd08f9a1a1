#!/usr/bin/env python3
"""Closed-loop mission with a fault schedule (issue 15): run_mission with `faults:=FILE`, the
sensor topics reaching the stack through fault_injector, and the mission bag recorded.

Parameters (private): world, mission, faults, time_limit [s sim], navigation (navigation.yaml,
for the proximity radius), and
- expect: reached (all waypoints, no contact, and the robot's true final position within the
  proximity radius of the last waypoint: a fault must not finish a mission early), or
  `failed: TEXT` (the mission ends, no contact, its reason holds TEXT: a clear end);
Times of the windows count from the fault schedule's origin (faults/origin in the bag: the
first nonzero cmd_vel with `start_on: cmd_vel`), as the schedule's own:
- stopped: list of [t0, t1] windows of sim time [s] in which the true speed stays under
  stopped_speed [m/s] (default 0.05): the robot is held while its data is missing (and it was
  driving in the second before each window);
- stops: list of [t0, t1]: the true speed falls under stopped_speed at some time in [t0, t1]
  (a node killed at t0 is back after a time the test cannot know: the robot must have stopped,
  not stayed stopped; driving in the second before t0);
- stops_when_silent: list of [topic, t0, within]: the topic falls silent (a gap of more than
  SILENCE in its bag times) at or after t0, and the true speed falls under stopped_speed within
  `within` [s] of its last message before the gap (a killed node: counted from when it is down,
  not from the kill request, which takes a load-dependent time to act);
- respawned: nodes that must have died and come back (metrics.json `respawns`);
- heading_error_max: [deg] bound on |odom's yaw - the true yaw| over the whole run (a compass
  that flips must not turn the odometry);
- steady_heading: list of [t0, t1, deg]: the true yaw stays within deg of its value at t0 in
  [t0, t1] (nor the robot);
- logged: texts that must be in the nodes' output (roslaunch.log): the errors naming bad input.

Nothing lost (issue 15): the simulator publishes each sensor on a fixed grid of sim time
(sim.yaml rates), so the bag must hold every stamp of that grid on every sensor topic, from the
first ground truth (the simulator's first step) to the end of the recording, save those the
schedule's drops were meant to take: none lost on the way through the injector and rosbag.
"""
import math
import os
import sys
import tempfile
import unittest

import rosbag
import rospkg
import rospy
import rostest
import yaml

from andabata_bringup.faults import load_schedule
from andabata_navigation.odometry import euler_from_quaternion

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402


# the simulator's sensor topics and their rate in sim.yaml
SENSOR_RATES = (('scan', 'laser'), ('joint_states', 'joint_states'), ('imu/data', 'imu'),
                ('imu/mag', 'imu'), ('gps/fix', 'gps'), ('ground_truth/odom', 'ground_truth'))
CLOCK_SKEW = 0.2   # [s] sim: a drop applies by the injector's clock at receipt, near the stamp
SHUTDOWN_SPREAD = 0.5   # [s] sim: the recorded topics end this close together
SILENCE = 0.15          # [s] sim: a longer gap in a 50 Hz topic is a dead publisher (max_lag 0.1)


def read_bag(bag_path):
    """(the fault schedule's origin [s] or None, {sensor topic: [messages]}, [bag times [s] of
    cmd_vel]) of the bag."""
    messages = {}
    origin = None
    commands = []
    wanted = ['faults/origin', 'cmd_vel', 'odom'] + [t for t, _ in SENSOR_RATES]
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, t in bag.read_messages(topics=wanted + ['/' + t for t in wanted]):
            topic = topic.lstrip('/')
            if topic == 'faults/origin':
                origin = msg.data.to_sec()
            elif topic == 'cmd_vel':
                commands.append(t.to_sec())
            else:
                messages.setdefault(topic, []).append(msg)
    return origin, messages, commands


def truth_track(messages, origin):
    """[(t [s] since the fault schedule's origin, x, y, speed [m/s])] of ground_truth/odom."""
    track = []
    for msg in messages:
        v = msg.twist.twist.linear
        track.append((msg.header.stamp.to_sec() - origin, msg.pose.pose.position.x,
                      msg.pose.pose.position.y, math.hypot(v.x, v.y)))
    return track


def yaw(msg):
    q = msg.pose.pose.orientation
    return euler_from_quaternion(q.x, q.y, q.z, q.w)[2]


def heading_errors(odom, truth, origin):
    """[(t [s] since the origin, |odom's yaw - the true yaw| [deg])] at the stamps both have."""
    true = {round(m.header.stamp.to_sec(), 3): yaw(m) for m in truth}
    errors = []
    for m in odom:
        t = round(m.header.stamp.to_sec(), 3)
        if t in true:
            off = math.remainder(yaw(m) - true[t], 2.0 * math.pi)
            errors.append((t - origin, abs(math.degrees(off))))
    return errors


def lost_messages(messages, rates, origin, schedule):
    """Why the bag does not hold every message the simulator published, or []."""
    start = messages['ground_truth/odom'][0].header.stamp.to_sec()
    ends = {t: messages[t][-1].header.stamp.to_sec() for t, _ in SENSOR_RATES if t in messages}
    problems = ['%s: not in the bag' % t for t, _ in SENSOR_RATES if t not in messages]
    if start > 0.05:
        problems.append('ground_truth/odom: the first message is stamped %.3f s' % start)
    end = max(ends.values())
    for topic, rate in ((t, rates[t]) for t, _ in SENSOR_RATES if t in messages):
        drops = [(f.start + origin, f.start + f.duration + origin) for f in schedule.faults
                 if f.action == 'drop' and f.topic == topic]
        dropped_at_end = [1 for t0, t1 in drops if t0 - CLOCK_SKEW <= end <= t1 + CLOCK_SKEW]
        if ends[topic] < end - SHUTDOWN_SPREAD - 1.0 / rate and not dropped_at_end:
            problems.append('%s: recorded until %.3f s only' % (topic, ends[topic]))
        ticks = [round(m.header.stamp.to_sec() * rate) for m in messages[topic]]
        held = set(ticks)
        if len(held) < len(ticks):
            problems.append('%s: %d messages twice' % (topic, len(ticks) - len(held)))
        lost = [k / rate for k in range(math.ceil(start * rate - 1e-6), max(ticks) + 1)
                if k not in held and not [1 for t0, t1 in drops
                                          if t0 - CLOCK_SKEW <= k / rate <= t1 + CLOCK_SKEW]]
        if lost:
            problems.append('%s: %d messages lost (stamped %s)' % (topic, len(lost), lost[:5]))
    return problems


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
        expect = rospy.get_param('~expect')
        if expect == 'reached':
            self.assertEqual(code, 0, 'mission failed: %s%s' % (metrics['reason'], where))
            self.assertEqual(metrics['waypoints_reached'], metrics['waypoints_total'], where)
        else:
            self.assertTrue(expect.startswith('failed: '), 'expect: reached or failed: TEXT')
            self.assertEqual(code, 1, 'the mission did not fail%s' % where)
            self.assertIn(expect[len('failed: '):], metrics['reason'], where)
        for node in rospy.get_param('~respawned', []):
            self.assertIn(node, metrics['respawns'], 'not killed and respawned' + where)
        with open(os.path.join(out, 'roslaunch.log'), errors='replace') as f:
            console = f.read()
        for text in rospy.get_param('~logged', []):
            self.assertIn(text, console, 'not logged' + where)

        origin, messages, commands = read_bag(os.path.join(out, 'mission.bag'))
        self.assertIsNotNone(origin, 'no faults/origin in the bag: the schedule never started'
                             + where)
        self.assertIn('ground_truth/odom', messages, 'no ground truth in the bag' + where)
        sim = os.path.join(rospkg.RosPack().get_path('andabata_bullet_sim'), 'config', 'sim.yaml')
        with open(sim) as f:
            sim = yaml.safe_load(f)
        rates = {t: float(sim[key]['rate']) for t, key in SENSOR_RATES}
        with open(rospy.get_param('~faults')) as f:
            schedule = load_schedule(yaml.safe_load(f))
        self.assertEqual(lost_messages(messages, rates, origin, schedule), [],
                         'the bag lacks messages the simulator published' + where)
        track = truth_track(messages['ground_truth/odom'], origin)
        with open(mission) as f:
            last = yaml.safe_load(f)['waypoints'][-1]
        radius = float(rospy.get_param('~navigation/waypoint_navigator/'
                                                     'proximity_radius'))
        _, x, y, _ = track[-1]
        if expect == 'reached':
            self.assertLessEqual(math.hypot(x - last['east'], y - last['north']), radius + 0.5,
                                 'the mission ended away from its last waypoint' + where)
        slow = float(rospy.get_param('~stopped_speed', 0.05))
        for t0, t1 in rospy.get_param('~stopped', []) + rospy.get_param('~stops', []):
            # driving just before, or the window proves nothing
            self.assertTrue([v for t, _, _, v in track if t0 - 1.5 <= t <= t0 - 0.5 and v > 0.1],
                            'not driving before [%g, %g] s%s' % (t0, t1, where))
        for topic, t0, within in rospy.get_param('~stops_when_silent', []):
            self.assertEqual(topic, 'cmd_vel', 'only cmd_vel is read for silences')
            times = [t - origin for t in commands]
            last = next((a for a, b in zip(times, times[1:]) if a >= t0 and b - a > SILENCE),
                        None)
            self.assertIsNotNone(last, '%s never silent after %g s%s' % (topic, t0, where))
            self.assertTrue([v for t, _, _, v in track if t0 - 1.5 <= t <= t0 - 0.5 and v > 0.1],
                            'not driving before %g s%s' % (t0, where))
            stop = [t for t, _, _, v in track if last <= t <= last + within and v <= slow]
            self.assertTrue(stop, 'still moving %g s after the last %s (%.2f s): %s%s' % (
                within, topic, last, [(round(t, 2), round(v, 2)) for t, _, _, v in track
                                      if last <= t <= last + within + 0.5], where))
        if rospy.has_param('~heading_error_max'):
            errors = heading_errors(messages.get('odom', []), messages['ground_truth/odom'],
                                    origin)
            self.assertGreater(len(errors), 100, 'odom and ground truth: no common stamps' + where)
            t, worst = max(errors, key=lambda e: e[1])
            self.assertLessEqual(worst, float(rospy.get_param('~heading_error_max')),
                                 "odom's yaw %.1f deg off the true yaw at %.2f s%s"
                                 % (worst, t, where))
        for t0, t1, bound in rospy.get_param('~steady_heading', []):
            yaws = [(m.header.stamp.to_sec() - origin, math.degrees(yaw(m)))
                    for m in messages['ground_truth/odom']
                    if t0 <= m.header.stamp.to_sec() - origin <= t1]
            self.assertTrue(yaws, 'no ground truth in [%g, %g] s%s' % (t0, t1, where))
            turned = [(round(t, 2), round(y - yaws[0][1], 1)) for t, y in yaws
                      if abs(math.remainder(y - yaws[0][1], 360.0)) > bound]
            self.assertEqual(turned[:5], [], 'the robot turned in [%g, %g] s%s' % (t0, t1, where))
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
