#!/usr/bin/env python3
"""The mission report is written whatever happens (issue 15): a mission killed mid-way, four
ways (the simulator, roslaunch or the ROS master killed with SIGKILL, run_mission itself sent
SIGTERM as a batch system would), still leaves metrics.json and report.html with a reason, and
nothing running.
"""
import os
import signal
import sys
import tempfile
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402

TEST = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # test/: worlds, missions
WORLD = os.path.join(TEST, 'worlds', 'rock.yaml')
MISSION = os.path.join(TEST, 'missions', 'straight_25m.yaml')
DRIVEN = 2.0   # [s] wall time the robot drives before the kill


def child(pid, program):
    """pid of the child of pid whose command line runs program, or None."""
    try:
        with open('/proc/%d/task/%d/children' % (pid, pid)) as f:
            kids = [int(k) for k in f.read().split()]
    except OSError:
        return None
    for kid in kids:
        try:
            with open('/proc/%d/cmdline' % kid) as f:
                if program in f.read():
                    return kid
        except OSError:
            pass
    return None


class MissionReportWhateverHappens(unittest.TestCase):

    def killed_midway(self, name, victim, sig):
        """Starts a mission, sends sig to victim(run_mission pid, out) once the robot has
        driven a little, and returns (exit code, metrics or None, console, out)."""
        out = tempfile.mkdtemp(prefix='andabata_killed_%s_' % name)
        console_path = os.path.join(out, 'console.txt')
        with open(console_path, 'w') as console:
            proc = mission_runs.start_mission(
                ['--world', WORLD, '--mission', MISSION, '--rtf', '0', '--sync', '--record',
                 '--out', out], console)
        try:
            started = mission_runs.wait_for_text(os.path.join(out, 'roslaunch.log'),
                                                 'steering: driving', 300)
            time.sleep(DRIVEN)
            pid = victim(proc.pid, out)
            self.assertTrue(started and pid, 'the robot did not drive or no %s; see %s'
                            % (name, out))
            os.kill(pid, sig)
            code = proc.wait(300)
        finally:
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGINT)
                proc.wait(120)
        with open(console_path, errors='replace') as f:
            console = f.read()
        return code, mission_runs.metrics_of(out), console, out

    def assertReported(self, code, metrics, console, out, reason=None):
        """A report, and nothing left running; a failure naming reason, if given."""
        where = '\n(report in %s)\n%s' % (out, console[-3000:])
        self.assertIsNotNone(metrics, 'no metrics.json' + where)
        self.assertGreater(metrics['duration_s'], 0.0, 'killed before it drove' + where)
        if reason is not None:
            self.assertNotEqual(code, 0, where)
            self.assertFalse(metrics['success'], where)
            self.assertIn(reason, metrics['reason'], where)
        self.assertTrue(os.path.isfile(os.path.join(out, 'report.html')), 'no report' + where)
        self.assertEqual(mission_runs.leftovers(out), [], 'processes left running' + where)

    def test_simulator_killed(self):
        code, metrics, console, out = self.killed_midway(
            'simulator', lambda _, out: mission_runs.wait_for_process(out, 'bullet_sim', 10),
            signal.SIGKILL)
        self.assertReported(code, metrics, console, out, 'node died: bullet_sim')

    def test_roslaunch_killed(self):
        code, metrics, console, out = self.killed_midway(
            'roslaunch', lambda pid, _: child(pid, 'roslaunch'), signal.SIGKILL)
        self.assertReported(code, metrics, console, out, 'roslaunch exited')

    def test_master_killed(self):
        # the nodes keep their connections without a master: the mission may even be reached
        code, metrics, console, out = self.killed_midway(
            'master', lambda pid, _: child(pid, 'rosmaster'), signal.SIGKILL)
        self.assertReported(code, metrics, console, out)

    def test_run_mission_terminated(self):
        code, metrics, console, out = self.killed_midway(
            'terminated', lambda pid, _: pid, signal.SIGTERM)
        self.assertReported(code, metrics, console, out, 'interrupted')


if __name__ == '__main__':
    rospy.init_node('fault_report_test')
    rostest.rosrun('andabata_bringup', 'fault_report', MissionReportWhateverHappens)
