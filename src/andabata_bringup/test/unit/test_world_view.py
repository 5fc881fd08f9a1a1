import numpy as np
import pytest

from andabata_bringup.world_view import (Obstacle, WorldView, circle, ellipse, free_goal,
                                         load_world_view, mission_goal, points_in_polygon,
                                         polygon_distances, rectangle, segment)


def test_rectangle_corners_are_counter_clockwise_and_rotated():
    r = rectangle(1.0, 2.0, 4.0, 2.0, np.pi / 2)
    assert np.allclose(sorted(r[:, 0]), [0, 0, 2, 2])
    assert np.allclose(sorted(r[:, 1]), [0, 0, 4, 4])
    area = 0.5 * np.sum(r[:, 0] * np.roll(r[:, 1], -1) - np.roll(r[:, 0], -1) * r[:, 1])
    assert area == pytest.approx(8.0)


def test_points_in_polygon():
    square = rectangle(0, 0, 2, 2)
    inside = points_in_polygon(np.array([[0, 0], [0.99, 0.99], [1.01, 0], [0, -3]]), square)
    assert inside.tolist() == [True, True, False, False]


def test_polygon_distance_separate_touching_and_overlapping():
    obstacle = rectangle(0, 0, 2, 2)
    robots = np.stack([rectangle(4, 0, 2, 2), rectangle(2, 0, 2, 2), rectangle(0.5, 0.5, 1, 1),
                       rectangle(3, 3, 2, 2, np.pi / 4)])
    d = polygon_distances(robots, obstacle)
    assert d[0] == pytest.approx(2.0)
    assert d[1] == pytest.approx(0.0, abs=1e-9)
    assert d[2] == 0.0
    # Diamond centred at (3, 3), half-diagonal sqrt(2): its edge x + y = 6 - sqrt(2) faces the
    # square's corner (1, 1) at (4 - sqrt(2)) / sqrt(2).
    assert d[3] == pytest.approx((4 - np.sqrt(2)) / np.sqrt(2), abs=1e-9)


def test_circle_is_conservative_and_segment_has_thickness():
    c = circle(0, 0, 1.0, vertices=16)
    assert np.all(np.linalg.norm(c, axis=1) >= 1.0)
    wall = segment(0, 0, 10, 0, 0.2)
    assert points_in_polygon(np.array([[5, 0.09]]), wall)[0]
    assert not points_in_polygon(np.array([[5, 0.11]]), wall)[0]


def test_ellipse_holds_the_ellipse_and_turns_with_yaw():
    e = ellipse(1.0, 2.0, 2.0, 0.5, np.pi / 2, vertices=32)
    assert points_in_polygon(np.array([[1.0, 3.99], [1.49, 2.0]]), e).all()
    assert not points_in_polygon(np.array([[3.0, 2.0]]), e)[0]


def _open_world(obstacles=(), start=(0.0, 0.0, 0.0), goal=None):
    return WorldView(extent=(-25.0, 25.0, -25.0, 25.0), obstacles=list(obstacles), start=start,
                     goal=goal)


def test_free_goal_is_straight_ahead_in_an_open_world():
    assert free_goal(_open_world(start=(-5.0, 2.0, 0.0)), 20.0) == pytest.approx([15.0, 2.0])


def test_free_goal_turns_left_then_right_away_from_a_hazard_and_ignores_puddles():
    rock = Obstacle('rock', circle(20.0, 0.0, 1.0), 1.0)
    left = free_goal(_open_world([rock]), 20.0)
    assert left == pytest.approx([20 * np.cos(np.pi / 8), 20 * np.sin(np.pi / 8)])
    left_rock = Obstacle('rock', circle(left[0], left[1], 1.0), 1.0)
    right = free_goal(_open_world([rock, left_rock]), 20.0)
    assert right == pytest.approx([left[0], -left[1]])
    puddle = Obstacle('puddle', circle(20.0, 0.0, 1.0))
    assert free_goal(_open_world([puddle]), 20.0) == pytest.approx([20.0, 0.0])


def test_free_goal_keeps_3_m_inside_the_extent_and_none_when_nothing_is_free():
    facing_edge = _open_world(start=(10.0, 0.0, 0.0))        # 20 m ahead is outside
    goal = free_goal(facing_edge, 20.0)
    assert np.hypot(goal[0] - 10.0, goal[1]) == pytest.approx(20.0)
    assert abs(goal[0]) < 22 and abs(goal[1]) < 22
    assert free_goal(_open_world(), 40.0) is None


def test_mission_goal_is_the_world_s_own_goal_else_the_free_goal(tmp_path):
    assert mission_goal(_open_world(goal=(3.0, -4.0)), 20.0) == pytest.approx([3.0, -4.0])
    assert mission_goal(_open_world(), 20.0) == pytest.approx([20.0, 0.0])
    world = tmp_path / 'w.yaml'
    world.write_text('extent: [50, 50]\nterrain: {type: flat}\ngoal: {x: 12.5, y: -3.0}\n')
    assert load_world_view(str(world)).goal == (12.5, -3.0)
