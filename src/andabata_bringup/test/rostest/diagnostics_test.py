#!/usr/bin/env python3
"""/diagnostics carries every status of every node of ours, and on a healthy run (the stack at
rest, no mission) all of them are OK at once. Waits on wall time (~wall_limit): the classifier
may take 30 s to load; rates are measured on sim time, so the machine's load does not matter."""
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

# node: the tasks its updater reports (HeaderlessTopicDiagnostic adds " topic status")
EXPECTED = {
    'bullet_sim': ['simulator'],
    'scan_assembler': ['assembly', 'scan topic status', 'points/levelled topic status'],
    'feature_extractor': ['features', 'points/features topic status'],
    'traversability_classifier': ['model', 'points/classified topic status'],
    'odometry_node': ['odometry', 'odom topic status'],
    'reactive_navigator': ['direction', 'traversability_map topic status'],
    'steering_node': ['watchdogs', 'cmd_vel topic status'],
    'waypoint_navigator': ['mission', 'navigation_goal topic status'],
    'view_node': ['views'],
}
NAMES = ['%s: %s' % (node, task) for node, tasks in EXPECTED.items() for task in tasks]
LEVELS = {DiagnosticStatus.OK: 'OK', DiagnosticStatus.WARN: 'WARN',
          DiagnosticStatus.ERROR: 'ERROR', DiagnosticStatus.STALE: 'STALE'}


class Diagnostics(unittest.TestCase):

    def test_every_node_reports_and_all_are_ok(self):
        latest = {}
        rospy.Subscriber('/diagnostics', DiagnosticArray,
                         lambda msg: latest.update((s.name, s) for s in msg.status))
        deadline = time.monotonic() + float(rospy.get_param('~wall_limit'))
        all_ok = False
        while time.monotonic() < deadline and not rospy.is_shutdown() and not all_ok:
            time.sleep(0.5)
            snapshot = dict(latest)
            all_ok = all(n in snapshot and snapshot[n].level == DiagnosticStatus.OK
                         for n in NAMES)
        report = '\n'.join('%s: %s' % (n, '%s %s' % (LEVELS.get(s.level, s.level), s.message)
                                       if s else 'never seen')
                           for n, s in ((n, snapshot.get(n)) for n in NAMES))
        rospy.loginfo('diagnostics at the end:\n%s', report)
        missing = [n for n in NAMES if n not in snapshot]
        self.assertEqual(missing, [], 'no status on /diagnostics:\n' + report)
        self.assertTrue(all_ok, 'not all OK within the wall limit:\n' + report)
        # what each node says of itself
        self.assertEqual(snapshot['steering_node: watchdogs'].message, 'no_mission')
        self.assertEqual(snapshot['waypoint_navigator: mission'].message, 'idle')
        self.assertEqual(snapshot['traversability_classifier: model'].message, 'model loaded')
        values = dict((kv.key, kv.value) for kv in snapshot['bullet_sim: simulator'].values)
        self.assertGreater(float(values['rtf']), 0.0)
        self.assertIn('sync: holds', values)


if __name__ == '__main__':
    rospy.init_node('diagnostics_test')
    rostest.rosrun('andabata_bringup', 'diagnostics', Diagnostics)
