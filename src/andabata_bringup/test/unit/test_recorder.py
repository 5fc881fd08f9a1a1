import math
import struct
from types import SimpleNamespace

import numpy as np
import pytest
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Header

from andabata_bringup import recorder as rec
from andabata_bringup.launch_log import LaunchLog
from andabata_bringup.mission_log import MissionLog, PolarMap
from andabata_bringup.outcome import Limits, MissionMonitor
from andabata_bringup.recorder import MissionRecorder, cloud_header, cloud_points
from andabata_msgs.cloud_arrays import classified_cloud

STARTUP = {'goal_timeout': 60.0, 'clock_stall_timeout': 30.0, 'playback_drain': 5.0,
           'respawn_wait': 15.0}


class Wall:
    def __init__(self):
        self.t = 1000.0

    def __call__(self):
        return self.t


def recorder(stride=1, datum=None):
    wall = Wall()
    monitor = MissionMonitor(Limits(time_limit=100.0), waypoints=[[5, 0], [10, 0]])
    r = MissionRecorder(MissionLog(), monitor, SimpleNamespace(datum=datum), truth_rate=10.0,
                        cloud_stride=stride, wall=wall)
    return r, monitor, wall


def test_goal_status_values_are_actionlibs():
    for name in ('PENDING', 'ACTIVE', 'PREEMPTED', 'SUCCEEDED', 'ABORTED', 'REJECTED',
                 'PREEMPTING', 'RECALLING'):
        assert getattr(rec, name) == getattr(GoalStatus, name)


def test_the_mission_starts_at_the_goal_stamp_and_ends_with_the_result():
    r, monitor, _ = recorder()
    r.on_clock(12.0)
    r.on_status([(rec.PENDING, 10.0, '')])
    assert not r.goal_received
    r.on_status([(rec.ACTIVE, 10.0, '')])
    assert r.goal_received and r.t_goal == 10.0 and monitor.running
    r.on_clock(20.0)
    r.on_feedback(10.0, 1)
    r.on_clock(30.0)
    r.on_result(True, 'all_reached', 2)
    assert r.log.waypoint_times == [20.0, 30.0]
    assert monitor.outcome == (True, 'all_reached')
    r.finish()
    assert (r.log.t_start, r.log.t_end) == (10.0, 30.0)


def test_a_goal_that_ended_without_a_result_ends_from_its_status():
    r, monitor, wall = recorder()
    r.on_status([(rec.ACTIVE, 1.0, '')])
    r.on_status([(rec.ABORTED, 1.0, 'blocked')])
    assert not r.result_missed(3.0)
    wall.t += 4.0
    assert r.result_missed(3.0)
    r.watch(LaunchLog(), since=wall.t, startup=STARTUP)
    assert monitor.outcome[0] is False and 'blocked' in monitor.outcome[1]


def test_truth_is_thinned_to_its_rate_and_gps_needs_a_datum():
    r, monitor, _ = recorder()
    yaw = 0.5
    q = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    for k in range(50):  # 50 Hz for 1 s
        r.on_truth(k / 50, (k / 50, 0.0, 0.0), q)
    r.on_gps(0.0, 0, 37.0, -4.0)  # no datum: not kept
    r.finish()
    assert len(r.log.truth) in (9, 10)  # every 0.1 s, give or take float sums
    assert r.log.truth[3, 6] == pytest.approx(yaw)
    assert monitor.distance == pytest.approx(0.98)
    assert len(r.log.gps) == 0
    r, _, _ = recorder(datum=(37.0, -4.0))
    r.on_gps(1.0, 0, 37.0, -4.0)
    r.on_gps(2.0, -1, 37.0, -4.0)  # no fix
    r.finish()
    np.testing.assert_allclose(r.log.gps, [[1.0, 0.0, 0.0]], atol=1e-6)


def test_every_nth_cloud_is_kept_and_maps_get_their_directions():
    r, _, _ = recorder(stride=2)
    cloud = np.array([[0, 0, 0, 1], [1, 0, 0, 2], [2, 0, 0, 2]], np.float32)
    for k in range(4):
        r.on_classified(3.3 * k, 3, cloud)
    assert sorted(r.log.clouds) == [0.0, 6.6]
    assert r.log.scans[1]['label_2'] == 2
    r.on_map(PolarMap(scan_id=1, map_index=0, stamp=3.4, center=(0, 0), radii=np.ones(3),
                      labels=np.zeros((2, 2), np.uint8), scan_stamp=3.3000000001))
    r.on_direction(1, 0, 0.1, 0.2, 0.3, False)
    r.finish()
    m = r.log.maps[0]
    assert (m.scan_stamp, m.heading, m.goal_direction, m.direction, m.valid) == \
        (3.3, 0.1, 0.2, 0.3, False)
    assert 3.3 in r.log.arrivals['traversability_map']


def test_a_respawned_node_is_logged_and_the_mission_goes_on():
    r, monitor, wall = recorder()
    r.on_clock(12.5)
    launch = LaunchLog()
    launch.feed('died steering_node-7 -9 respawn\n')
    r.watch(launch, since=wall.t, startup=STARTUP)
    wall.t += 3.0
    launch.feed('restarted steering_node-7\n')
    r.watch(launch, since=wall.t, startup=STARTUP)
    wall.t += 20.0
    r.watch(launch, since=wall.t, startup=STARTUP)
    assert monitor.outcome is None
    assert r.log.respawns == [(12.5, 'steering_node')]


def test_a_dead_node_ends_the_mission_when_roslaunch_exits():
    r, monitor, wall = recorder()
    launch = LaunchLog()
    launch.feed('died bullet_sim-2 1 respawn\n')
    r.watch(launch, since=wall.t, startup=STARTUP, launch_code=1)
    assert monitor.outcome == (False, 'node died: bullet_sim (exit code 1)')


def test_the_watch_ends_runs_that_go_wrong():
    r, monitor, wall = recorder()
    launch = LaunchLog()
    launch.feed('died bullet_sim-2 1 respawn\n')
    r.watch(launch, since=wall.t, startup=STARTUP)
    assert monitor.outcome is None   # it may still be respawned
    wall.t += 16.0
    r.watch(launch, since=wall.t, startup=STARTUP)
    assert monitor.outcome[0] is False and 'bullet_sim' in monitor.outcome[1]

    r, monitor, wall = recorder()   # no respawn="true": no wait, whatever the sim does next
    launch = LaunchLog()
    launch.feed('died waypoint_navigator-11 -9 final\n')
    r.watch(launch, since=wall.t, startup=STARTUP)
    assert monitor.outcome == (False, 'node died: waypoint_navigator (exit code -9)')

    r, monitor, wall = recorder()
    wall.t += 61.0
    r.watch(LaunchLog(), since=wall.t - 61.0, startup=STARTUP)
    assert 'no /clock from the simulator' in monitor.outcome[1]

    r, monitor, wall = recorder()
    r.on_clock(5.0)
    r.on_status([(rec.ACTIVE, 1.0, '')])
    wall.t += 31.0
    r.watch(LaunchLog(), since=wall.t, startup=STARTUP)
    assert 'stalled' in monitor.outcome[1]

    r, monitor, wall = recorder()
    r.watch(LaunchLog(), since=wall.t, startup=STARTUP, launch_code=1, where='/tmp/x')
    assert monitor.outcome == (False, 'roslaunch exited (code 1); see /tmp/x/roslaunch.log')

    r, monitor, wall = recorder()
    r.watch(LaunchLog(), since=wall.t, startup=STARTUP, interrupted=True)
    assert monitor.outcome[0] is False

    r, monitor, wall = recorder()
    launch = LaunchLog()
    launch.feed('finished rosbag_play-9\n')
    r.watch(launch, since=wall.t, startup=STARTUP, playback=True)
    assert monitor.running
    wall.t += 6.0
    r.watch(launch, since=wall.t, startup=STARTUP, playback=True)
    assert monitor.outcome == (True, 'playback finished')


def cloud_message(points, labels):
    header = Header(frame_id='odom')
    header.stamp.secs, header.stamp.nsecs = 12, 500000000
    return classified_cloud(np.asarray(points, np.float64), labels, header)


def test_clouds_are_read_from_the_message_and_from_its_bytes():
    msg = cloud_message([[1, 2, 3], [4, 5, 6]], [1, 2])
    np.testing.assert_array_equal(cloud_points(msg), [[1, 2, 3, 1], [4, 5, 6, 2]])
    from io import BytesIO
    buff = BytesIO()
    msg.serialize(buff)
    assert cloud_header(buff.getvalue()) == (12.5, 2)
    msg.fields = msg.fields[:3]
    assert cloud_points(msg) is None


def test_header_parsing_skips_the_frame_id():
    frame = b'a_long_frame_name'
    buff = struct.pack('<IIII', 7, 3, 0, len(frame)) + frame + struct.pack('<II', 2, 5)
    assert cloud_header(buff) == (3.0, 10)
