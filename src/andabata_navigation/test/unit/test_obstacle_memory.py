"""Obstacle memory: points of earlier scans near the robot, bounded in age and distance."""
import numpy as np
import pytest

from andabata_navigation.obstacle_memory import ObstacleMemory


@pytest.fixture
def memory(nav_config):
    # The rule as measured (max_age 10 s); navigation.yaml ships it off (max_age 0).
    return ObstacleMemory.from_dict(dict(nav_config['reactive_navigator']['obstacle_memory'],
                                         max_age=10.0))


def test_max_age_zero_recalls_only_the_current_scan(nav_config):
    off = ObstacleMemory.from_dict(dict(nav_config['reactive_navigator']['obstacle_memory'],
                                        max_age=0.0))
    off.recall(1, 0.0, 0.0, (0.0, 0.0), [[0.5, 0.0]])
    assert off.recall(2, 3.3, 3.3, (0.0, 0.0), np.zeros((0, 2))).shape == (0, 2)
    assert off.recall(3, 6.6, 6.6, (0.0, 0.0), [[0.4, 0.0]]).tolist() == [[0.4, 0.0]]


def test_post_that_left_the_scan_beside_the_robot_still_blocks(memory):
    # Scan 1 at t = 0: a post 2 m ahead of the robot at (0, 0).
    out = memory.recall(1, 0.0, 0.0, (0.0, 0.0), [[2.0, 0.0]])
    assert out.tolist() == [[2.0, 0.0]]
    # The robot drove 1.6 m east; scan 2 no longer sees the post (blind wedge), which is
    # now 0.4 m ahead of it: handed back relative to the new centre.
    out = memory.recall(2, 3.3, 3.5, (1.6, 0.0), np.zeros((0, 2)))
    assert out == pytest.approx(np.array([[0.4, 0.0]]))


def test_far_points_and_old_scans_are_not_recalled(memory):
    memory.recall(1, 0.0, 0.0, (0.0, 0.0), [[2.0, 0.0], [0.5, 0.0]])
    # 2 m away from the new centre: beyond the radius; 0.5 m east of the start: within.
    out = memory.recall(2, 3.3, 3.3, (0.0, 0.0), np.zeros((0, 2)))
    assert out.tolist() == [[0.5, 0.0]]
    # Past max_age the first scan is forgotten, whatever the distance.
    out = memory.recall(3, memory.max_age + 1.0, memory.max_age + 1.0, (0.0, 0.0),
                        np.zeros((0, 2)))
    assert out.shape == (0, 2)


def test_the_current_scan_is_not_doubled_and_points_are_thinned(memory):
    pts = np.array([[0.3, 0.0], [0.31, 0.0], [0.3, 0.01]])   # one 5 cm square
    a = memory.recall(1, 0.0, 0.0, (0.0, 0.0), pts)
    b = memory.recall(1, 0.0, 0.95, (0.0, 0.0), pts)   # map 1 of the same scan
    assert len(a) == len(b) == 3
    out = memory.recall(2, 3.3, 3.3, (0.0, 0.0), np.zeros((0, 2)))
    assert len(out) == 1


def test_time_going_backwards_clears_and_zero_age_turns_it_off(memory):
    memory.recall(1, 10.0, 10.0, (0.0, 0.0), [[0.5, 0.0]])
    assert memory.recall(2, 1.0, 1.0, (0.0, 0.0), np.zeros((0, 2))).shape == (0, 2)
    off = ObstacleMemory(0.0, 1.2)
    off.recall(1, 0.0, 0.0, (0.0, 0.0), [[0.5, 0.0]])
    assert off.recall(2, 1.0, 1.0, (0.0, 0.0), np.zeros((0, 2))).shape == (0, 2)


def test_bad_parameters_are_refused(nav_config):
    c = dict(nav_config['reactive_navigator']['obstacle_memory'])
    del c['radius']
    with pytest.raises(ValueError, match=r"missing \['radius'\]"):
        ObstacleMemory.from_dict(c)
    with pytest.raises(ValueError, match='max_age'):
        ObstacleMemory(-1.0, 1.0)
    with pytest.raises(ValueError, match='resolution'):
        ObstacleMemory(1.0, 1.0, 0.0)
