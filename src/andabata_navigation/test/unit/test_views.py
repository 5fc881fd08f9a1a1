import math

import numpy as np
import pytest

from andabata_msgs.msg import PointLabel, PolarTraversabilityMap
from andabata_navigation.polar_map import paper_radii
from andabata_navigation.views import (ARROW_COLOURS, CELL_COLOURS, POINT_COLOURS, PolarMapView,
                                       ScanTopView, scale_bar_length)

RED = CELL_COLOURS[PolarTraversabilityMap.NONTRAVERSABLE]
GREEN = CELL_COLOURS[PolarTraversabilityMap.TRAVERSABLE]


@pytest.fixture
def view(nav_config):
    c = nav_config['reactive_navigator']
    return PolarMapView(400, paper_radii(c['tau'], c['num_radii'], c['max_radius']),
                        c['num_sectors'])


def mask(img, colour):
    return np.all(img == np.array(colour, dtype=np.uint8), axis=2)


def polar_of_pixels(view, rows, cols):
    east = (cols - view.centre) / view.scale
    north = (view.centre - rows) / view.scale
    return np.hypot(east, north), np.mod(np.arctan2(north, east), 2 * np.pi)


def empty_labels(view):
    return np.full((view.num_sectors, view.num_annuli), PolarTraversabilityMap.EMPTY, np.uint8)


def test_one_red_cell_gives_red_pixels_in_that_cell_only(view):
    labels = empty_labels(view)
    s, a = 5, 3
    labels[s, a] = PolarTraversabilityMap.NONTRAVERSABLE
    img = view.draw(labels)
    assert img.shape == (400, 400, 3) and img.dtype == np.uint8
    rows, cols = np.nonzero(mask(img, RED))
    assert len(rows) > 100
    r, bearing = polar_of_pixels(view, rows, cols)
    width = 2 * math.pi / view.num_sectors
    px = 1.5 / view.scale   # a pixel and a half of rounding at the edges
    assert np.all(bearing >= s * width - px / r) and np.all(bearing <= (s + 1) * width + px / r)
    assert np.all(r >= view.radii[a] - px) and np.all(r <= view.radii[a + 1] + px)
    # the centre of the cell is red
    mid_r, mid_b = 0.5 * (view.radii[a] + view.radii[a + 1]), (s + 0.5) * width
    u, v = view.pixel(mid_r * math.cos(mid_b), mid_r * math.sin(mid_b))
    assert tuple(img[v, u]) == RED


def test_north_up_east_right_and_flat_labels(view):
    labels = empty_labels(view)
    labels[0, 0] = PolarTraversabilityMap.TRAVERSABLE                   # just north of east
    labels[view.num_sectors // 4, 0] = PolarTraversabilityMap.NONTRAVERSABLE   # just west of north
    img = view.draw(labels.ravel())   # the message's row-major layout
    r = 0.5 * (view.radii[0] + view.radii[1])
    u, v = view.pixel(r * math.cos(0.1), r * math.sin(0.1))
    assert u > view.centre and v < view.centre and tuple(img[v, u]) == GREEN
    b = math.pi / 2 + 0.1
    u, v = view.pixel(r * math.cos(b), r * math.sin(b))
    assert v < view.centre and tuple(img[v, u]) == RED
    # nothing red or green anywhere else: below the centre
    assert not mask(img[int(view.centre) + 2:], RED).any()
    assert not mask(img[int(view.centre) + 2:], GREEN).any()


def test_arrows_point_their_way_and_nan_draws_none(view):
    magenta = ARROW_COLOURS['chosen']
    top = slice(int(view.size * 0.15), int(view.centre) - 5)    # below the legend
    img = view.draw(empty_labels(view), direction=math.pi / 2)
    assert mask(img[top], magenta).sum() > 50                    # north: up
    assert not mask(img[int(view.centre) + 5:], magenta).any()
    img = view.draw(empty_labels(view), direction=float('nan'), goal_direction=-math.pi / 2)
    assert not mask(img[top], magenta).any()
    assert mask(img[int(view.centre) + 5:], ARROW_COLOURS['goal']).sum() > 50   # south: down


def test_bad_maps_rejected(view):
    with pytest.raises(ValueError, match='labels for 32 sectors x 9 annuli'):
        view.draw(np.zeros(10, np.uint8))
    labels = empty_labels(view)
    labels[2, 2] = 7
    with pytest.raises(ValueError, match=r'unknown cell labels \[7\]'):
        view.draw(labels)
    with pytest.raises(ValueError, match='radii'):
        PolarMapView(400, [1.0, 0.5, 2.0], 32)
    with pytest.raises(ValueError, match='image size'):
        PolarMapView(10, [1.0, 2.0], 32)
    assert view.fits(400, view.radii.tolist(), view.num_sectors)
    assert not view.fits(300, view.radii, view.num_sectors)


FOOTPRINT = [[0.335, 0.33], [-0.335, 0.33], [-0.335, -0.33], [0.335, -0.33]]


def test_top_view_colours_and_places_points():
    top = ScanTopView(500, 10.0, FOOTPRINT)
    x, y = 100.0, -50.0    # points in odom, the robot away from the origin
    pts = np.array([[x + 3.0, y, 0.0], [x, y + 5.0, 1.0], [x - 4.0, y - 4.0, 0.0],
                    [x + 50.0, y, 0.0], [np.nan, y, 0.0]])
    labels = np.array([PointLabel.NONTRAVERSABLE, PointLabel.TRAVERSABLE,
                       PointLabel.NO_RETURN, PointLabel.NONTRAVERSABLE, PointLabel.TRAVERSABLE],
                      dtype=np.uint32)
    img = top.draw(pts, labels, x, y, 0.0)
    for (e, n), label in (((3.0, 0.0), PointLabel.NONTRAVERSABLE),
                          ((0.0, 5.0), PointLabel.TRAVERSABLE),
                          ((-4.0, -4.0), PointLabel.NO_RETURN)):
        u, v = top.pixels(e, n)
        assert tuple(img[v, u]) == POINT_COLOURS[label]
        assert mask(img, POINT_COLOURS[label]).sum() == 1   # one pixel each; 50 m away: none
    u, v = top.pixels(0.0, 5.0)
    assert v < top.centre             # north is up


def test_top_view_footprint_turns_with_heading_and_scale_bar():
    long_robot = [[0.5, 0.2], [-0.5, 0.2], [-0.5, -0.2], [0.5, -0.2]]
    top = ScanTopView(500, 10.0, long_robot)
    img = top.draw(np.zeros((0, 3)), np.zeros(0, np.uint32), 0.0, 0.0, math.pi / 2)
    black = mask(img, (0, 0, 0))
    # heading north: the rear edge 0.5 m below the centre, the left side 0.2 m west
    for e, n in ((0.0, -0.5), (-0.2, 0.0), (0.2, 0.3)):
        u, v = top.pixels(e, n)
        assert black[v - 1:v + 2, u - 1:u + 2].any(), (e, n)
    for e, n in ((0.5, 0.0), (-0.5, 0.0), (0.0, -0.3)):
        u, v = top.pixels(e, n)
        assert not black[v - 2:v + 3, u - 2:u + 3].any(), (e, n)
    # the scale bar: 2 m at 25 px/m, a black row 50 px long at the bottom left
    assert top.bar == 2
    row = black[top.size - 10, :]
    assert row[10:10 + 51].all() and not row[10 + 51:top.size // 2].any()
    # no heading (no odometry yet): no footprint drawn
    img = top.draw(np.zeros((0, 3)), np.zeros(0, np.uint32), 0.0, 0.0, float('nan'))
    assert not mask(img[:top.size - 40], (0, 0, 0)).any()


def test_top_view_point_size_and_bad_parameters():
    top = ScanTopView(300, 6.0, FOOTPRINT, point_size=3)
    img = top.draw([[2.0, 2.0, 0.0]], [PointLabel.INDEFINITE], 0.0, 0.0, 0.0)
    assert mask(img, POINT_COLOURS[PointLabel.INDEFINITE]).sum() == 9
    with pytest.raises(ValueError, match='range'):
        ScanTopView(300, 0.0, FOOTPRINT)


def test_scale_bar_is_round():
    assert scale_bar_length(20.0) == 2
    assert scale_bar_length(24.0) == 2
    assert scale_bar_length(60.0) == 10
    assert scale_bar_length(3.0) == 0.5
