#!/usr/bin/env python3
"""Record a live mission, play the bag back through playback.launch, compare.

The same 3D scans and maps must come out, and at least 95 % of the point labels must be
identical, over the scans both stacks could see whole (see playback_compare.window). Both runs
are paced (live at 2x, the bag at half speed) so that a loaded machine's stalled nodes do not
cost either run a map or a scan.
"""
import os
import sys
import tempfile
import unittest

import rosbag
import rospy
import rostest

from andabata_bringup.mission_log import MissionLog
from andabata_bringup.playback_compare import compare

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402

TEST = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # test/: worlds, missions
WORLD = os.path.join(TEST, 'worlds', 'rock.yaml')
MISSION = os.path.join(TEST, 'missions', 'straight_10m.yaml')


def sensor_span(bag_path, topic='scan'):
    """Header stamps [s] of the first and the last 2D scan in the bag."""
    with rosbag.Bag(bag_path) as bag:
        stamps = [msg.header.stamp.to_sec() for _, msg, _ in bag.read_messages(topics=[topic])]
    return min(stamps), max(stamps)


class Playback(unittest.TestCase):

    def test_playback_gives_the_same_scans_maps_and_labels(self):
        live_dir = tempfile.mkdtemp(prefix='andabata_live_')
        code, metrics, text = mission_runs.run_mission(
            ['--world', WORLD, '--mission', MISSION, '--rtf', '2', '--sync', '--record',
             '--cloud-stride', '1', '--out', live_dir])
        self.assertEqual(code, 0, 'live mission failed (%s)\n%s' % (live_dir, text[-3000:]))
        bag = os.path.join(live_dir, 'mission.bag')
        self.assertTrue(os.path.isfile(bag), 'no bag in %s' % live_dir)
        play_dir = tempfile.mkdtemp(prefix='andabata_playback_')
        code, _, text = mission_runs.run_mission(
            ['--playback', bag, '--world', WORLD, '--mission', MISSION, '--rtf', '0.5',
             '--cloud-stride', '1', '--out', play_dir])
        self.assertEqual(code, 0, 'playback failed (%s)\n%s' % (play_dir, text[-3000:]))
        self.assertEqual(mission_runs.leftovers(play_dir), [])
        live = MissionLog.load(os.path.join(live_dir, 'mission_log.npz'))
        play = MissionLog.load(os.path.join(play_dir, 'mission_log.npz'))
        span = sensor_span(bag)
        result = compare(live, play, *span)
        where = ' %s (bag %.3f-%.3f s, live %s, playback %s)' % (result, span[0], span[1],
                                                                 live_dir, play_dir)
        self.assertGreaterEqual(result['scans_live'], 3, where)
        self.assertEqual(result['scans_playback'], result['scans_live'], where)
        self.assertEqual(result['scans_matched'], result['scans_live'], where)
        self.assertEqual(result['maps_playback'], result['maps_live'], where)
        self.assertGreaterEqual(result['label_agreement'], 0.95, where)


if __name__ == '__main__':
    rospy.init_node('playback_test')
    rostest.rosrun('andabata_bringup', 'playback', Playback)
