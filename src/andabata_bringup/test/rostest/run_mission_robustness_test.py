#!/usr/bin/env python3
"""run_mission on bad input, a node dying mid-mission and Ctrl-C.

Bad input: says which, exits 2, starts nothing. A dead node that is not respawned (the
waypoint navigator: it holds the mission's goal): the mission fails naming it and nothing is
left running (respawned nodes: fault_node_kills.test). Ctrl-C: clean shutdown, exit 130, a
partial report.
"""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402

TEST = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # test/: worlds, missions
WORLD = os.path.join(TEST, 'worlds', 'rock.yaml')
MISSION = os.path.join(TEST, 'missions', 'straight_25m.yaml')


def bad_run(*args):
    out = tempfile.mkdtemp(prefix='andabata_bad_')
    proc = subprocess.run(mission_runs.command(list(args) + ['--out', out]),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, timeout=120)
    return proc.returncode, proc.stdout, out


class RunMissionRobustness(unittest.TestCase):

    def assertNothingStarted(self, out):
        self.assertFalse(os.path.exists(os.path.join(out, 'roslaunch.log')))
        self.assertFalse(os.path.exists(os.path.join(out, 'rosmaster.log')))

    def test_missing_world_file(self):
        code, text, out = bad_run('--world', '/nonexistent/w.yaml', '--mission', MISSION)
        self.assertEqual(code, 2, text)
        self.assertIn('world file not found: /nonexistent/w.yaml', text)
        self.assertNothingStarted(out)

    def test_missing_mission_file(self):
        code, text, out = bad_run('--world', WORLD, '--mission', '/nonexistent/m.yaml')
        self.assertEqual(code, 2, text)
        self.assertIn('mission file not found: /nonexistent/m.yaml', text)
        self.assertNothingStarted(out)

    def test_malformed_world_names_the_field(self):
        path = os.path.join(tempfile.mkdtemp(), 'bad.yaml')
        with open(path, 'w') as f:
            f.write('extent: [40, 30]\nobjects:\n  - {class: volcano, x: 0, y: 0}\n')
        code, text, out = bad_run('--world', path, '--mission', MISSION)
        self.assertEqual(code, 2, text)
        self.assertIn('volcano', text)
        self.assertIn('objects[0]', text)
        self.assertNothingStarted(out)

    def test_bad_values_and_unknown_options(self):
        for args, words in ((['--rtf', 'fast'], '--rtf'), (['--seed', '-3'], '--seed'),
                            (['--time-limit', '-5'], '--time-limit'),
                            (['--colour', 'red'], 'unrecognized arguments: --colour'),
                            (['colour:=red'], "unknown launch argument 'colour'"),
                            (['world:=x'], 'set by run_mission'),
                            (['notanarg'], 'name:=value')):
            code, text, out = bad_run('--world', WORLD, '--mission', MISSION, *args)
            self.assertEqual(code, 2, '%s: %s' % (args, text))
            self.assertIn(words, text)
            self.assertNothingStarted(out)

    def start(self, name):
        out = tempfile.mkdtemp(prefix='andabata_%s_' % name)
        console = open(os.path.join(out, 'console.txt'), 'w')
        proc = mission_runs.start_mission(['--world', WORLD, '--mission', MISSION, '--rtf', '0',
                                           '--sync', '--out', out], console)
        started = mission_runs.wait_for_text(os.path.join(out, 'console.txt'), 'mission started',
                                             240)
        if not started:
            os.kill(proc.pid, signal.SIGINT)
            proc.wait(120)
        self.assertTrue(started, 'mission did not start; see %s' % out)
        return proc, out

    def test_node_dying_fails_the_mission_naming_it(self):
        proc, out = self.start('node_death')
        pid = mission_runs.wait_for_process(out, 'waypoint_navigator', 10)
        self.assertIsNotNone(pid)
        time.sleep(3.0)
        os.kill(pid, signal.SIGKILL)
        code = proc.wait(180)
        metrics = mission_runs.metrics_of(out)
        self.assertEqual(code, 1)
        self.assertIn('node died: waypoint_navigator', metrics['reason'])
        self.assertEqual(mission_runs.leftovers(out), [])

    def test_ctrl_c_shuts_down_cleanly_with_a_partial_report(self):
        proc, out = self.start('ctrl_c')
        time.sleep(5.0)
        os.kill(proc.pid, signal.SIGINT)
        code = proc.wait(180)
        self.assertEqual(code, 130)
        metrics = mission_runs.metrics_of(out)
        self.assertEqual(metrics['reason'], 'interrupted by the user')
        self.assertTrue(os.path.isfile(os.path.join(out, 'report.html')))
        self.assertEqual(mission_runs.leftovers(out), [])


if __name__ == '__main__':
    rospy.init_node('run_mission_robustness_test')
    rostest.rosrun('andabata_bringup', 'run_mission_robustness', RunMissionRobustness)
