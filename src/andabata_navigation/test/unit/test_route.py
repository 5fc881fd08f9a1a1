"""Route: a path round the remembered obstacles, whose carrot replaces the goal bearing in G."""
import math
import os

import numpy as np
import pytest

from andabata_navigation.direction import (DirectionChooser, DirectionParams, sector_centres,
                                           wrap_angle)
from andabata_navigation.footprint import circumradius, footprint_from_urdf, half_width
from andabata_navigation.labels import CELL_TRAVERSABLE
from andabata_navigation.route import RouteParams, RoutePlanner

URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..',
                    'andabata_description', 'urdf', 'andabata.urdf')


def wall(a, b, step=0.05):
    """Points every step [m] from a to b (x, y)."""
    n = int(math.ceil(math.dist(a, b) / step)) + 1
    return np.column_stack([np.linspace(a[0], b[0], n), np.linspace(a[1], b[1], n)])


# A baffle: a cup 3 m ahead of the robot at (0, 0), open toward it, the goal 5 m behind it.
BAFFLE = np.concatenate([wall((3.0, -2.5), (3.0, 2.5)), wall((1.0, 2.5), (3.0, 2.5)),
                         wall((1.0, -2.5), (3.0, -2.5))])
GOAL = (7.0, 0.0)


@pytest.fixture
def params(nav_config):
    return RouteParams.from_dict(nav_config['reactive_navigator']['route'])


@pytest.fixture
def planner(params, nav_config):
    with open(URDF) as f:
        footprint = footprint_from_urdf(f.read())
    padding = nav_config['reactive_navigator']['footprint_padding']
    return RoutePlanner(params, half_width(footprint) + padding, circumradius(footprint) + padding)


def test_route_goes_round_the_baffle_that_the_straight_bearing_points_into(planner):
    planner.remember(1, 0.0, 0.0, (0.0, 0.0), BAFFLE)
    route = planner.plan((0.0, 0.0), GOAL)
    assert route.reason == ''
    assert route.path[0] == pytest.approx([0.0, 0.0])
    assert route.path[-1] == pytest.approx(GOAL)
    # The path leaves the cup round one of its side walls, never through the back wall...
    assert np.abs(route.path[:, 1]).max() > 2.5 + planner.clearance
    d = np.min(np.hypot(*(route.path[:, None, :] - BAFFLE[None, :, :]).transpose(2, 0, 1)),
               axis=1)
    assert d.min() >= planner.clearance - planner.params.resolution
    # ...and the carrot leads there: far to the side of the straight bearing (0 rad).
    assert abs(route.bearing) > 0.6


def test_the_carrot_turns_the_reactive_choice_away_from_the_baffle(planner):
    # On an all-green map with nothing in reach, J = G / T picks the goal bearing it is given:
    # straight into the cup with the straight bearing, round it with the route's.
    planner.remember(1, 0.0, 0.0, (0.0, 0.0), BAFFLE)
    route = planner.plan((0.0, 0.0), GOAL)
    chooser = DirectionChooser(DirectionParams(0.15, 0.15, 1.0, 0.3, lines_per_sector=16))
    labels = np.full((32, 9), CELL_TRAVERSABLE)
    straight = chooser.choose(labels, 0.0, 0.0, 0.0).direction
    hinted = chooser.choose(labels, route.bearing, 0.0, 0.0).direction
    step = 2 * math.pi / sector_centres(32 * 16).size
    assert abs(straight) <= step
    assert abs(wrap_angle(hinted - route.bearing)) <= step


def test_no_path_gives_the_straight_bearing_and_a_reason(planner):
    # The goal inside a closed fence.
    fence = np.concatenate([wall((6.0, -1.5), (6.0, 1.5)), wall((6.0, 1.5), (9.0, 1.5)),
                            wall((9.0, 1.5), (9.0, -1.5)), wall((9.0, -1.5), (6.0, -1.5))])
    planner.remember(1, 0.0, 0.0, (7.5, 0.0), fence - (7.5, 0.0))   # seen from inside
    route = planner.plan((0.0, 0.0), (7.5, 1.0))
    assert route.reason.startswith('no route: the goal cannot be reached')
    assert route.bearing == pytest.approx(math.atan2(1.0, 7.5))
    assert route.path.shape == (0, 2)
    # A goal right beside an obstacle point: no route either, with its own reason.
    route = planner.plan((0.0, 0.0), (6.0, 0.1))
    assert 'within' in route.reason and route.bearing == pytest.approx(math.atan2(0.1, 6.0))


def test_without_obstacles_the_route_is_the_straight_bearing(planner):
    route = planner.plan((1.0, 2.0), (4.0, 5.0))
    assert route.reason == ''
    assert route.bearing == pytest.approx(math.pi / 4, abs=0.06)
    assert route.reach == math.inf   # the chord to the carrot is clear


def test_round_a_close_bend_the_carrot_is_the_farthest_path_point_in_view(planner, params):
    # A wall across x = 1.2 with a gap from y = 0.3 to 1.6, the goal behind it to the right:
    # the path bends round the wall's end at (1.2, 0.3), 1.24 m from the robot.
    gap = np.concatenate([wall((1.2, -4.0), (1.2, 0.3)), wall((1.2, 1.6), (1.2, 4.0))])
    planner.remember(1, 0.0, 0.0, (0.0, 0.0), gap)
    route = planner.plan((0.0, 0.0), (4.0, -2.0))
    assert route.reason == ''
    assert planner.turn_clearance <= route.reach < params.lookahead
    # The chord to the carrot keeps the clearance; toward the far carrot it would not.
    chord = np.linspace(0.0, 1.0, 50)[:, None] * route.reach * np.array(
        [math.cos(route.bearing), math.sin(route.bearing)])
    d = np.hypot(*(chord[:, None, :] - gap[None, :, :]).transpose(2, 0, 1))
    assert d.min() >= planner.clearance - planner.params.resolution
    assert route.bearing > math.atan2(0.3 + planner.clearance, 1.2) - 0.1   # above the end


def test_goal_beyond_the_window_is_approached_round_the_baffle(planner, params):
    planner.remember(1, 0.0, 0.0, (0.0, 0.0), BAFFLE)
    route = planner.plan((0.0, 0.0), (params.window + 20.0, 0.0))
    assert route.reason == '' and abs(route.bearing) > 0.6
    assert np.abs(route.path).max() <= params.window + 1e-9


def test_obstacles_are_kept_in_the_fixed_frame_for_max_age_only(planner, params):
    # Seen from (1, 0) the baffle is 1 m closer; remembered in the fixed frame, same route.
    planner.remember(1, 0.0, 0.0, (1.0, 0.0), BAFFLE - (1.0, 0.0))
    assert abs(planner.plan((0.0, 0.0), GOAL).bearing) > 0.6
    # Points beyond range are not kept.
    planner.remember(2, 3.3, 3.3, (0.0, 0.0), [[params.range + 1.0, 0.0]])
    assert len(planner.memory.points()) == len(planner.memory.scans[0][2])
    # Past max_age the baffle is forgotten: straight again.
    later = params.max_age + 10.0
    planner.remember(3, later, later, (0.0, 0.0), np.zeros((0, 2)))
    assert planner.plan((0.0, 0.0), GOAL).bearing == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize('change', [{'lookahead': 0.0}, {'resolution': -0.1},
                                    {'window': 0.05}, {'max_age': 0.0}, {'range': float('nan')},
                                    {'near_cost': -1.0}])
def test_bad_params_are_refused(nav_config, change):
    d = dict(nav_config['reactive_navigator']['route'], **change)
    with pytest.raises(ValueError, match='route'):
        RouteParams.from_dict(d)


def test_missing_or_unknown_params_are_named(nav_config):
    d = dict(nav_config['reactive_navigator']['route'])
    del d['lookahead']
    with pytest.raises(ValueError, match='missing .*lookahead'):
        RouteParams.from_dict(d)
    with pytest.raises(ValueError, match='unknown .*speed'):
        RouteParams.from_dict(dict(nav_config['reactive_navigator']['route'], speed=1.0))
    params = RouteParams.from_dict(nav_config['reactive_navigator']['route'])
    for clearance, turn in ((-1.0, 0.5), (0.5, 0.4)):
        with pytest.raises(ValueError, match='clearance'):
            RoutePlanner(params, clearance, turn)


def test_route_keeps_off_a_narrow_gap_when_a_wide_one_is_near(planner):
    # A wall across x = 3 with a channel 0.9 m wide and 2 m long on the straight line (the
    # centre passes 0.45 m from its walls: inside the turning circle's reach) and a 3 m
    # opening 1.5 m to the left.
    gap = np.concatenate([wall((3.0, -5.0), (3.0, -0.45)), wall((3.0, 0.45), (3.0, 1.5)),
                          wall((3.0, 4.5), (3.0, 6.0)), wall((2.0, 0.45), (4.0, 0.45)),
                          wall((2.0, -0.45), (4.0, -0.45))])
    planner.remember(1, 0.0, 0.0, (1.0, 0.0), gap - (1.0, 0.0))
    route = planner.plan((0.0, 0.0), GOAL)
    crossing = route.path[np.argmin(np.abs(route.path[:, 0] - 3.0)), 1]
    assert 1.5 + planner.clearance < crossing < 4.5 - planner.clearance
    # With near_cost 0 the shortest path takes the narrow gap; with the wide one closed, so
    # does the route with near_cost.
    planner.params.near_cost = 0.0
    crossing = planner.plan((0.0, 0.0), GOAL).path
    assert abs(crossing[np.argmin(np.abs(crossing[:, 0] - 3.0)), 1]) < 0.1
    planner.params.near_cost = 2.0
    planner.remember(2, 3.3, 3.3, (1.0, 0.0), wall((3.0, 1.5), (3.0, 4.5)) - (1.0, 0.0))
    crossing = planner.plan((0.0, 0.0), GOAL).path
    assert abs(crossing[np.argmin(np.abs(crossing[:, 0] - 3.0)), 1]) < 0.1
