"""run_mission's subscriber callbacks on real messages (no master: the callbacks are called
directly): each message lands in the MissionRecorder as the plain values it carries."""
import math
import os
from types import SimpleNamespace

import genpy
import pytest
import rospkg
import yaml
from actionlib_msgs.msg import GoalStatus, GoalStatusArray
from andabata_msgs.msg import (FollowWaypointsActionFeedback, FollowWaypointsActionResult,
                               PolarTraversabilityMap)
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from visualization_msgs.msg import Marker

from andabata_bringup.mission_log import MissionLog
from andabata_bringup.outcome import Limits, MissionMonitor
from andabata_bringup.topic_recorder import TopicRecorder

CONFIG = os.path.join(rospkg.RosPack().get_path('andabata_bringup'), 'config', 'mission.yaml')


@pytest.fixture
def recorder():
    with open(CONFIG) as f:
        config = yaml.safe_load(f)
    monitor = MissionMonitor(Limits(time_limit=100.0, stop_on_collision=False),
                             waypoints=[[5, 0], [10, 0]])
    r = TopicRecorder(MissionLog(), monitor, SimpleNamespace(datum=None), config)
    yield r, config['action']
    r.finish()


def stamped(msg, t):
    msg.header.stamp = genpy.Time.from_sec(t)
    return msg


def test_clock_truth_and_collisions(recorder):
    r, _ = recorder
    r.callbacks['/clock'](Clock(clock=genpy.Time.from_sec(3.5)))
    assert r.clock == 3.5
    odom = stamped(Odometry(), 3.5)
    odom.pose.pose.position.x, odom.pose.pose.position.y = 1.0, 2.0
    odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(0.25), math.cos(0.25)
    r.callbacks['ground_truth/odom'](odom)
    r.callbacks['ground_truth/collisions'](stamped(Marker(ns='rock', text='rock_3'), 3.6))
    r.callbacks['ground_truth/collisions'](stamped(Marker(), 3.7))
    assert r.log.collisions == [(pytest.approx(3.6), 'rock rock_3'),
                                (pytest.approx(3.7), 'an obstacle')]
    r.finish()
    assert r.log.truth[0, 1:3].tolist() == [1.0, 2.0]
    assert r.log.truth[0, 6] == pytest.approx(0.5)


def test_a_map_becomes_a_polar_map(recorder):
    r, _ = recorder
    m = stamped(PolarTraversabilityMap(scan_id=4, map_index=0, num_sectors=3,
                                       radii=[0.5, 1.0, 2.0], labels=bytes(range(6))), 9.0)
    m.scan_stamp = genpy.Time.from_sec(8.0000004)
    m.center.x, m.center.y = 1.5, -2.0
    r.callbacks['traversability_map'](m)
    got = r.log.maps[0]
    assert (got.scan_id, got.map_index, got.stamp, got.center) == (4, 0, 9.0, (1.5, -2.0))
    assert got.scan_stamp == 8.0 and got.labels.tolist() == [[0, 1], [2, 3], [4, 5]]
    assert 8.0 in r.log.arrivals['traversability_map']


def test_the_action_topics_start_and_end_the_mission(recorder):
    r, action = recorder
    r.callbacks['/clock'](Clock(clock=genpy.Time.from_sec(10.0)))
    status = GoalStatus(status=GoalStatus.ACTIVE)
    status.goal_id.stamp = genpy.Time.from_sec(10.0)
    r.callbacks[action + '/status'](GoalStatusArray(status_list=[status]))
    assert r.goal_received and r.t_goal == 10.0
    feedback = FollowWaypointsActionFeedback()
    feedback.status.goal_id.stamp = genpy.Time.from_sec(10.0)
    feedback.feedback.current_index = 1
    r.callbacks['/clock'](Clock(clock=genpy.Time.from_sec(20.0)))
    r.callbacks[action + '/feedback'](feedback)
    result = FollowWaypointsActionResult()
    result.result.success, result.result.waypoints_reached = False, 1
    result.status.text = 'blocked'
    r.callbacks[action + '/result'](result)
    assert r.log.waypoint_times == [20.0]
    assert r.monitor.outcome[0] is False and 'blocked' in r.monitor.outcome[1]


def test_every_topic_has_a_subscriber(recorder):
    r, _ = recorder
    assert sorted(s.name.lstrip('/') for s in r.subs) == sorted(
        t.lstrip('/') for t in r.callbacks)
    assert len(r.subs) == 13
