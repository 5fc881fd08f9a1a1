#!/usr/bin/env python3
"""Closed-loop mission through run_mission: the outcome in metrics.json is the expected one.

Parameters (private): world, mission, expect (reached | unreachable), time_limit [s sim],
seed. run_mission runs the whole stack on its own master in the simulator's synchronous mode,
so the outcome does not depend on the machine's load.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402


class MissionOutcome(unittest.TestCase):

    def test_outcome(self):
        world = rospy.get_param('~world')
        mission = rospy.get_param('~mission')
        expect = rospy.get_param('~expect')
        limit = float(rospy.get_param('~time_limit'))
        out = tempfile.mkdtemp(prefix='andabata_%s_' % expect)
        code, metrics, output = mission_runs.run_mission(
            ['--world', world, '--mission', mission, '--seed', str(rospy.get_param('~seed', 1)),
             '--rtf', '0', '--sync', '--time-limit', str(limit), '--out', out])
        where = '\n(report in %s)\n%s' % (out, output[-3000:])
        self.assertIsNotNone(metrics, 'no metrics.json' + where)
        self.assertEqual(mission_runs.leftovers(out), [], 'processes left running' + where)
        if expect == 'reached':
            self.assertEqual(code, 0, 'mission failed: %s%s' % (metrics['reason'], where))
            self.assertTrue(metrics['success'])
            self.assertEqual(metrics['waypoints_reached'], metrics['waypoints_total'])
            self.assertEqual(metrics['collisions'], 0, where)
            self.assertEqual(metrics['ditch_time_s'], 0.0, where)
            # Contact is judged by the simulator; min_clearance_m (conservative footprints of the
            # world file) is reported, not asserted.
            self.assertGreater(metrics['scans'], 5)
            self.assertGreaterEqual(metrics['maps'], 2 * metrics['scans'] - 3)
        else:
            self.assertEqual(code, 1, 'unreachable goal did not fail' + where)
            self.assertFalse(metrics['success'])
            self.assertEqual(metrics['waypoints_reached'], 0)
            self.assertTrue(any(w in metrics['reason'] for w in ('timeout', 'stuck', 'navigator')),
                            'unclear failure reason %r%s' % (metrics['reason'], where))
            # Ended by its limit, not hanging: sim time within the limit plus one check period.
            self.assertLessEqual(metrics['duration_s'], limit + 5.0, where)
            self.assertEqual(metrics['collisions'], 0, where)


if __name__ == '__main__':
    rospy.init_node('mission_outcome_test')
    rostest.rosrun('andabata_bringup', 'mission_outcome', MissionOutcome)
