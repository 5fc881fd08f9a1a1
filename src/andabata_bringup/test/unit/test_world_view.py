import numpy as np
import pytest

from andabata_bringup.world_view import (circle, ellipse, points_in_polygon, polygon_distances,
                                         rectangle, segment)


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
