#!/usr/bin/env python3
"""The clock jumping backwards (issue 15): a short live mission is recorded, then played with
`rosbag play --loop` through playback.launch, so that /clock goes back to the bag's start at
each loop. After each of the first two jumps the stack must carry on from the new time: odom,
classified clouds and maps stamped in the new loop come out (TF buffers, timers and the
odometry start over), every node that published /diagnostics before the first jump publishes
them again in each new loop (a stock diagnostic_updater waits for the old time to come back), no
node dies or prints a traceback, and the nodes say the clock went back.
"""
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2

from andabata_msgs.msg import PolarTraversabilityMap

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402

TEST = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # test/: worlds, missions
WORLD = os.path.join(TEST, 'worlds', 'rock.yaml')
MISSION = os.path.join(TEST, 'missions', 'straight_10m.yaml')
RECORD = 20.0   # [s] sim time recorded: six half turns of the scanner, the first map at ~7 s
JUMPS = 2       # loops to see through
WAIT = 600.0    # [s] wall time the playback may take for them


class Watch:
    """Header stamps of the outputs, split at each backward jump of /clock (wall order)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.clock = None
        self.jumps = []                     # [(clock before [s], clock after [s])]
        self.after = {}                     # topic -> [stamp [s]] since the last jump
        self.resumed = []                   # per jump: the topics stamped in the new loop
        self.diagnosed = set()              # nodes on /diagnostics before the first jump
        self.subs = [rospy.Subscriber('/clock', Clock, self.on_clock, queue_size=100)]
        for topic, kind in (('odom', Odometry), ('points/classified', PointCloud2),
                            ('traversability_map', PolarTraversabilityMap)):
            self.subs.append(rospy.Subscriber(topic, kind, self.on_output, topic,
                                              queue_size=100))
        self.subs.append(rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diagnostics,
                                          queue_size=100))

    def expected(self):
        """What must come again after each jump."""
        return {'odom', 'points/classified', 'traversability_map'} | {
            'diagnostics of ' + n for n in self.diagnosed}

    def on_clock(self, msg):
        t = msg.clock.to_sec()
        with self.lock:
            if self.clock is not None and t < self.clock - 1.0:
                self.jumps.append((self.clock, t))
                self.resumed.append(set())
            self.clock = t

    def on_output(self, msg, topic):
        with self.lock:
            # stamped before the clock value the last jump left: a message of the new loop
            if self.jumps and msg.header.stamp.to_sec() < self.jumps[-1][0] - 1.0:
                self.resumed[-1].add(topic)

    def on_diagnostics(self, msg):
        # status names are "<node>: <task>"
        nodes = {s.name.split(':')[0] for s in msg.status}
        with self.lock:
            if not self.jumps:
                self.diagnosed |= nodes
            elif msg.header.stamp.to_sec() < self.jumps[-1][0] - 1.0:
                self.resumed[-1] |= {'diagnostics of ' + n for n in nodes}

    def done(self):
        with self.lock:
            return len(self.resumed) > JUMPS or (len(self.resumed) == JUMPS
                                                 and self.resumed[-1] >= self.expected())


class ClockJump(unittest.TestCase):

    def test_the_stack_carries_on_after_the_clock_jumps_back(self):
        live = tempfile.mkdtemp(prefix='andabata_jump_live_')
        code, metrics, text = mission_runs.run_mission(
            ['--world', WORLD, '--mission', MISSION, '--seed', '1', '--rtf', '0', '--sync',
             '--record', '--time-limit', str(RECORD), '--out', live])
        bag = os.path.join(live, 'mission.bag')
        self.assertTrue(os.path.isfile(bag), 'no bag (%s, code %s)\n%s'
                        % (live, code, text[-3000:]))
        watch = Watch()
        log_path = os.path.join(tempfile.mkdtemp(prefix='andabata_jump_play_'), 'roslaunch.log')
        with open(log_path, 'w') as log:
            play = subprocess.Popen(
                ['roslaunch', 'andabata_bringup', 'playback.launch', 'bag:=' + bag,
                 'world:=' + WORLD, 'client:=false', 'rate:=0.5', 'play_args:=--loop'],
                stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
            deadline = time.monotonic() + WAIT
            while not watch.done() and time.monotonic() < deadline and play.poll() is None:
                time.sleep(1.0)
            exited = play.poll()
            log.flush()
            running = os.path.getsize(log_path)  # what the nodes said before the stop
            os.killpg(play.pid, signal.SIGINT)
            play.wait(timeout=60)
        with open(log_path, errors='replace') as f:
            console = f.read()
        where = '\n(playback log %s)\n%s' % (log_path, console[-3000:])
        self.assertIsNone(exited, 'roslaunch ended by itself' + where)
        self.assertGreaterEqual(len(watch.jumps), JUMPS, 'the clock did not jump back %d '
                                'times: %s%s' % (JUMPS, watch.jumps, where))
        self.assertTrue(watch.diagnosed, 'no /diagnostics before the first jump' + where)
        for i, topics in enumerate(watch.resumed[:JUMPS]):
            self.assertEqual(watch.expected() - topics, set(),
                             'after jump %d (%.1f -> %.1f s) these did not come again%s'
                             % (i + 1, watch.jumps[i][0], watch.jumps[i][1], where))
        # while running (rospy nodes may print a traceback when they publish in the stop)
        for bad in ('process has died', 'Traceback'):
            self.assertFalse(bad in console[:running], '%r in the output%s' % (bad, where))
        for said in ('odometry: the clock went back', 'scan_assembler: scan stamp went '
                     'backwards', 'Detected jump back in time'):
            self.assertTrue(said in console, '%r not in the output%s' % (said, where))


if __name__ == '__main__':
    rospy.init_node('fault_clock_jump_test')
    rostest.rosrun('andabata_bringup', 'fault_clock_jump', ClockJump)
