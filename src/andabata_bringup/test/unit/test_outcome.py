import numpy as np
import pytest

from andabata_bringup.outcome import Limits, MissionMonitor, time_limit_for
from andabata_bringup.world_view import rectangle


def drive(monitor, xs, ys, t0=0.0, dt=0.1):
    t = t0
    for x, y in zip(xs, ys):
        monitor.on_pose(t, x, y)
        t += dt
    return t


def test_success_from_the_navigator_result():
    m = MissionMonitor(Limits(), waypoints=[[5, 0], [10, 0]])
    m.start(0.0)
    drive(m, np.linspace(0, 10, 200), np.zeros(200))
    assert m.running
    m.on_feedback(1)
    assert m.waypoints_reached == 1
    m.on_result(True, 'all_reached', 2)
    assert m.outcome == (True, 'all_reached') and m.waypoints_reached == 2
    assert m.distance == pytest.approx(10.0)


def test_collision_stops_the_mission_only_when_configured():
    m = MissionMonitor(Limits())
    m.start(0.0)
    m.on_collision(3.0, 'rock')
    assert m.outcome[0] is False and 'collision with rock' in m.outcome[1]
    m = MissionMonitor(Limits(stop_on_collision=False))
    m.start(0.0)
    m.on_collision(3.0, 'rock')
    assert m.running and m.collisions == 1


def test_ditch_entry_fails():
    m = MissionMonitor(Limits(), ditches=[rectangle(5, 0, 2, 4)])
    m.start(0.0)
    drive(m, np.linspace(0, 3.9, 20), np.zeros(20))
    assert m.running
    drive(m, [4.1], [0.0], t0=5.0)
    assert not m.running and m.outcome[1].startswith('ditch')


def test_stuck_after_the_window_without_progress():
    m = MissionMonitor(Limits(stuck_time=30.0, stuck_distance=0.5))
    m.start(0.0)
    t = drive(m, np.linspace(0, 5, 100), np.zeros(100), dt=0.1)   # 10 s, 5 m
    assert m.running
    drive(m, 5 + 0.001 * np.arange(250), np.zeros(250), t0=t, dt=0.1)  # 25 s, 0.25 m
    assert m.running
    drive(m, 5.25 + 0.001 * np.arange(100), np.zeros(100), t0=t + 25, dt=0.1)
    assert not m.running and m.outcome[1].startswith('stuck')


def test_timeout_from_the_clock_alone():
    m = MissionMonitor(Limits(time_limit=100.0), waypoints=[[50, 0]])
    m.on_clock(5.0)
    m.start(5.0)
    m.on_clock(100.0)
    assert m.running
    m.on_clock(105.5)
    assert m.outcome[0] is False and 'timeout' in m.outcome[1] and 'waypoint 1 of 1' in m.outcome[1]


def test_first_outcome_wins_and_node_death_is_named():
    m = MissionMonitor(Limits())
    m.start(0.0)
    m.on_node_died('traversability_classifier', 1)
    m.on_result(True, 'all_reached', 1)
    assert m.outcome == (False, 'node died: traversability_classifier (exit code 1)')


def test_nothing_is_judged_before_the_start():
    m = MissionMonitor(Limits(time_limit=1.0))
    m.on_clock(50.0)
    m.on_collision(1.0, 'rock')
    drive(m, np.zeros(1000), np.zeros(1000))
    assert m.running


def test_time_limit_grows_with_the_route():
    short = time_limit_for((0, 0), [[25, 0]], 0.3)
    long = time_limit_for((0, 0), [[25, 0], [25, 50]], 0.3)
    assert short == pytest.approx(3 * 25 / 0.3 + 60)
    assert long > short


def test_distance_to_current_waypoint():
    m = MissionMonitor(Limits(), waypoints=[[3, 4], [10, 0]])
    m.on_pose(0.0, 0.0, 0.0)
    assert m.distance_to_waypoint() == pytest.approx(5.0)
    m.on_feedback(1)
    assert m.distance_to_waypoint() == pytest.approx(10.0)


def test_playback_is_not_judged():
    m = MissionMonitor(Limits(judge=False, time_limit=1.0), ditches=[rectangle(5, 0, 2, 4)],
                       waypoints=[[5, 0]])
    m.start(0.0)
    drive(m, np.linspace(0, 5, 50), np.zeros(50))
    m.on_collision(2.0, 'rock')
    m.on_result(True, 'all_reached', 1)
    m.on_clock(500.0)
    assert m.running and m.collisions == 1 and m.waypoints_reached == 1
    m.finish(True, 'playback finished')
    assert m.outcome == (True, 'playback finished')
