import math
import os

import numpy as np
import pytest

from andabata_navigation.direction import DirectionChooser, DirectionParams, blocked_lines
from andabata_navigation.footprint import circumradius, footprint_from_urdf, half_width
from andabata_navigation.labels import CELL_TRAVERSABLE
from andabata_navigation.steering import MODE_DRIVE, Steering, SteeringParams
from andabata_navigation.swept_arc import SweptArc, SweptArcParams

URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..',
                    'andabata_description', 'urdf', 'andabata.urdf')
V = 0.3   # [m/s] steering's v_sp


@pytest.fixture(scope='module')
def footprint():
    with open(URDF) as f:
        return footprint_from_urdf(f.read())


@pytest.fixture
def arc(footprint, robot, nav_config):
    """The swept arc as navigation.yaml and steering's parameters configure it."""
    c, s = nav_config['reactive_navigator'], nav_config['steering_node']
    a = c['swept_arc']
    return SweptArc(footprint, robot['y_icr'], robot['v_max'],
                    SweptArcParams(a['horizon'], a['step'], c['footprint_padding'], s['g'],
                                   s['slow_turns'], a['resolution']))


def chooser(nav_config, footprint, arc=None):
    c = nav_config['reactive_navigator']
    pad = c['footprint_padding']
    return DirectionChooser(DirectionParams(c['k1'], c['k2'], c['k3'], c['k4'],
                                            half_width(footprint) + pad, c['clearance_reach'],
                                            c['lines_per_sector'],
                                            turn_radius=circumradius(footprint) + pad,
                                            close_turn=c['close_turn']), arc=arc)


def test_straight_ahead_is_a_straight_line(arc):
    p = arc.poses([0.0], V)
    assert p.shape == (1, arc.steps, 3)
    assert p[0, -1] == pytest.approx([V * arc.params.horizon, 0.0, 0.0])


def test_tabulated_arcs_match_the_integrated_ones(arc):
    deltas = np.array([-3.1, -1.234, -0.2, 0.0, 0.777, 1.5, 3.14, 2 * math.pi + 0.5])
    exact = arc.poses((deltas + math.pi) % (2 * math.pi) - math.pi, V)
    assert np.allclose(arc.lookup(deltas, V), exact, atol=0.01)
    assert arc.lookup([0.5], 0.2)[0, -1, 0] < arc.lookup([0.5], V)[0, -1, 0]   # per speed


def test_arc_follows_steerings_control_law(arc, robot, nav_config):
    """Each step's (v, omega) is what steering commands for that heading error."""
    s = nav_config['steering_node']
    steering = Steering(robot['y_icr'], robot['v_max'],
                        SteeringParams(v_sp=V, g=s['g'], slow_turns=s['slow_turns']))
    steering.set_goal(True, 0.0, 0.0)
    steering.set_direction(True, 1.2, 0.0, MODE_DRIVE)
    steering.imu_time = 0.0
    p = arc.poses([1.2], V)[0]
    prev = np.zeros(3)
    dt = arc.params.step
    for k in range(3):
        v, omega, _ = steering.command(0.0, prev[2])
        assert (p[k, 2] - prev[2]) / dt == pytest.approx(omega)
        assert math.hypot(*(p[k, :2] - prev[:2])) / dt == pytest.approx(v, rel=1e-3)
        prev = p[k]
    # it turns toward the direction, never past it, and drives less far than straight ahead
    assert 0.0 < p[-1, 2] < 1.2 and np.linalg.norm(p[-1, :2]) < V * arc.params.horizon


def test_post_ahead_hits_the_arc_that_the_straight_corridor_misses(arc, nav_config, footprint):
    """A turn of 0.8 rad to the left drives on over 0.2 m before the chassis has turned: a post
    0.7 m ahead is outside the straight corridor of that line but on the arc."""
    post = np.array([[0.7, 0.0]])
    c = nav_config['reactive_navigator']
    lines = 4096
    line = int(round(0.8 / (2 * math.pi / lines) - 0.5))
    hw = half_width(footprint) + c['footprint_padding']
    assert not blocked_lines(post, lines, hw, c['clearance_reach'])[line]
    assert arc.hits(post, 0.0, [0.8], V)[0]
    # the same post 2 m ahead: out of reach within the horizon
    assert not arc.hits(post * 3, 0.0, [0.8], V)[0]
    # a post behind is never reached driving forward
    assert not arc.hits(-post, 0.0, [0.8, -0.8, 0.0], V).any()


def test_a_point_already_in_the_padding_is_checked_against_the_bare_footprint(arc, footprint):
    y = half_width(footprint) + 0.5 * arc.params.padding
    side = np.array([[0.0, y]])
    assert not arc.hits(side, 0.0, [0.0], V)[0]         # driving on past it: allowed
    assert arc.hits(side, 0.0, [1.5], V)[0]             # turning swings the side into it
    assert arc.hits(side, 0.0, [-1.5], V)[0]            # either way, beside the middle
    corner = np.array([[0.3, y]])                       # beside the front left corner
    assert arc.hits(corner, 0.0, [1.5], V)[0]
    assert not arc.hits(corner, 0.0, [-1.5], V)[0]      # the corner turns away from it


def test_world_aligned_points_and_heading(arc):
    """Points are relative to the robot in world axes; the heading turns them into base_link."""
    post = np.array([[0.0, 0.7]])   # 0.7 m north, the robot facing north
    assert arc.hits(post, math.pi / 2, [math.pi / 2 + 0.8], V)[0]
    assert not arc.hits(post, 0.0, [0.8], V)[0]


def test_chooser_skips_lines_whose_arc_hits(nav_config, footprint, arc):
    labels = np.full((32, 9), CELL_TRAVERSABLE)
    post = np.array([[0.7, 0.0]])
    goal = 0.8
    plain = chooser(nav_config, footprint).choose(labels, goal, 0.0, 0.0, obstacles=post)
    assert plain.valid and plain.direction == pytest.approx(goal, abs=0.02)
    swept = chooser(nav_config, footprint, arc).choose(labels, goal, 0.0, 0.0,
                                                        obstacles=post, speed=V)
    assert swept.valid and swept.direction > goal + 0.05   # turns wider, round the post
    assert not arc.hits(post, 0.0, [swept.direction], V)[0]
    # nothing near: the same choice as without the arc
    free = chooser(nav_config, footprint, arc).choose(labels, goal, 0.0, 0.0, speed=V)
    assert free.direction == pytest.approx(plain.direction)


def test_every_arc_hit_gives_no_valid_direction(nav_config, footprint, arc):
    ring = np.array([[0.8 * math.cos(a), 0.8 * math.sin(a)]
                     for a in np.linspace(0, 2 * math.pi, 48, endpoint=False)])
    labels = np.full((32, 9), CELL_TRAVERSABLE)
    c = chooser(nav_config, footprint, arc).choose(labels, 0.3, 0.0, 0.0, obstacles=ring,
                                                   speed=V)
    assert not c.valid and c.blocked.all() and np.all(np.isinf(c.j))


@pytest.mark.parametrize('kw, words', [
    (dict(horizon=0.0), 'horizon'), (dict(step=2.0), 'step'),
    (dict(padding=-0.1), 'padding'), (dict(g=0.0), 'g'), (dict(resolution=0.0), 'resolution'),
])
def test_bad_parameters_raise(kw, words):
    with pytest.raises(ValueError, match=words):
        SweptArcParams(**kw)


def test_bad_drive_constants_raise(footprint):
    with pytest.raises(ValueError, match='y_icr'):
        SweptArc(footprint, 0.0, 0.68)
