#!/usr/bin/env python3
"""Closed-loop puddle mission through run_mission: reached, no contact, and the chassis
rectangle of every ground-truth pose stays off the water (puddles are no hazard to the
simulator's contacts, so only the ground truth tells whether the robot drove through one).

Parameters (private): world, mission, time_limit [s sim], seed.
"""
import json
import os
import sys
import tempfile
import unittest

import rospy
import rostest

from andabata_bringup.metrics import robot_footprints
from andabata_bringup.mission_log import MissionLog
from andabata_bringup.world_view import load_world_view, polygon_distances

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402


class PuddleMission(unittest.TestCase):

    def test_reached_round_the_water(self):
        world = rospy.get_param('~world')
        limit = float(rospy.get_param('~time_limit'))
        out = tempfile.mkdtemp(prefix='andabata_puddle_')
        code, metrics, output = mission_runs.run_mission(
            ['--world', world, '--mission', rospy.get_param('~mission'),
             '--seed', str(rospy.get_param('~seed', 1)), '--rtf', '0', '--sync',
             '--time-limit', str(limit), '--out', out])
        where = '\n(report in %s)\n%s' % (out, output[-3000:])
        self.assertIsNotNone(metrics, 'no metrics.json' + where)
        self.assertEqual(mission_runs.leftovers(out), [], 'processes left running' + where)
        self.assertEqual(code, 0, 'mission failed: %s%s' % (metrics['reason'], where))
        self.assertEqual(metrics['waypoints_reached'], metrics['waypoints_total'])
        self.assertEqual(metrics['collisions'], 0, where)
        truth = MissionLog.load(os.path.join(out, 'mission_log.npz')).truth
        self.assertGreater(len(truth), 10, 'no ground truth' + where)
        puddles = [o for o in load_world_view(world).obstacles if o.cls == 'puddle']
        self.assertTrue(puddles, 'world without a puddle: ' + world)
        feet = robot_footprints(truth)
        for puddle in puddles:
            d = polygon_distances(feet, puddle.polygon)
            self.assertGreater(d.min(), 0.0, 'drove through the puddle at %s%s' % (
                json.dumps(truth[int(d.argmin()), 1:3].round(2).tolist()), where))


if __name__ == '__main__':
    rospy.init_node('puddle_mission_test')
    rostest.rosrun('andabata_bringup', 'puddle_mission', PuddleMission)
