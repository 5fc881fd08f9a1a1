import math

import numpy as np
import pytest

from andabata_navigation.direction import (DirectionChooser, count_clear, sector_centres,
                                           traversability, wrap_angle)
from andabata_navigation.labels import (CELL_EMPTY, CELL_INDEFINITE, CELL_NONTRAVERSABLE,
                                        CELL_TRAVERSABLE)

G, R, E, I = CELL_TRAVERSABLE, CELL_NONTRAVERSABLE, CELL_EMPTY, CELL_INDEFINITE
S, A = 32, 9


@pytest.fixture
def chooser(nav_config):
    c = nav_config['reactive_navigator']
    return DirectionChooser(c['k1'], c['k2'], c['k3'], c['k4'], c['blocked_annuli'],
                            c['clearance_sectors'])


def test_gains_come_from_yaml_with_paper_values(nav_config):
    c = nav_config['reactive_navigator']
    assert (c['k1'], c['k2'], c['k3'], c['k4']) == (0.15, 0.15, 1.0, 0.3)


def test_n_counts_green_until_red_grey_and_white_neither_count_nor_stop():
    labels = np.full((4, A), G)
    labels[0] = [G, G, R, G, G, G, G, G, G]      # red stops: 2
    labels[1] = [G, E, G, I, G, E, E, G, G]      # white/grey skipped: 5
    labels[2] = [E, E, E, E, E, E, E, E, E]      # nothing: 0
    labels[3] = [I, G, I, G, I, R, G, G, G]      # 2 green before red
    n, has_red = count_clear(labels)
    assert list(n) == [2, 5, 0, 2]
    assert list(has_red) == [True, False, False, True]
    assert count_clear(np.full((1, A), G))[0][0] == A   # outer edge ends the count


def test_t_wraps_around_the_sector_indices():
    n = np.zeros(S)
    n[0], n[1], n[S - 1] = 4, 6, 2
    t = traversability(n, k3=1.0, k4=0.3)
    # sector 0: neighbours 1 (6) and 31 (2): min*2 = 4
    assert t[0] == pytest.approx(1.0 * 5 + 0.3 * (6 + 2 - 4))
    # sector 31: neighbours 0 (4) and 30 (0)
    assert t[S - 1] == pytest.approx(1.0 * 3 + 0.3 * (4 + 0 - 4))
    # sector 1: neighbours 2 (0) and 0 (4)
    assert t[1] == pytest.approx(1.0 * 7 + 0.3 * (0 + 4 - 4))
    # n(i+1) + n(i-1) - |n(i+1) - n(i-1)| = 2 min(n(i+1), n(i-1))
    nn = np.random.default_rng(0).integers(0, 10, S)
    ref = [1.0 * (1 + nn[i]) + 0.3 * 2 * min(nn[(i + 1) % S], nn[(i - 1) % S]) for i in range(S)]
    assert np.allclose(traversability(nn, 1.0, 0.3), ref)


def test_sector_centres():
    d = sector_centres(S)
    assert d[0] == pytest.approx(math.radians(5.625))
    assert d[8] == pytest.approx(math.radians(95.625))
    assert d[31] == pytest.approx(math.radians(-5.625))


def test_clear_map_goes_to_the_goal(chooser):
    goal = math.radians(100.0)
    c = chooser.choose(np.full((S, A), G), goal, heading=0.0, previous=0.0)
    assert c.valid and c.sector == 8
    assert np.all(np.isfinite(c.j))


def test_goal_behind_an_obstacle_picks_a_clear_neighbouring_sector(chooser):
    labels = np.full((S, A), G)
    labels[8, 2:] = R      # obstacle 2.3 m away in the goal sector [90, 101.25) deg
    labels[7, 3:] = R      # and a little farther in the sector to its right
    goal, heading = math.radians(100.0), math.radians(90.0)
    c = chooser.choose(labels, goal, heading=heading, previous=heading)
    assert not c.blocked[8]        # not blocked: the cost J = G / T alone steers away
    assert c.valid
    assert c.sector == 9           # the clear neighbour, not the goal sector nor sector 7
    assert c.j[8] > c.j[9] and c.j[7] > c.j[9]


def test_wrap_around_of_the_goal_near_east(chooser):
    goal = math.radians(-3.0)
    c = chooser.choose(np.full((S, A), G), goal, heading=math.radians(3.0), previous=0.0)
    assert c.sector == 31
    assert c.g[31] == pytest.approx(math.radians(2.625) + 0.15 * math.radians(8.625)
                                    + 0.15 * math.radians(5.625))


def test_all_nontraversable_gives_no_valid_direction(chooser):
    c = chooser.choose(np.full((S, A), R), 0.3, 0.0, 0.0)
    assert not c.valid and c.sector == -1
    assert np.all(np.isinf(c.j))


def test_red_before_any_green_blocks_but_empty_map_does_not(chooser):
    labels = np.full((S, A), E)
    labels[:, 5] = R                  # a ring of obstacles behind empty cells
    assert not chooser.choose(labels, 0.0, 0.0, 0.0).valid
    c = chooser.choose(np.full((S, A), E), 1.0, 1.0, 1.0)
    assert c.valid and abs(wrap_angle(c.direction - 1.0)) < math.radians(5.7)


def test_red_in_the_innermost_annulus_blocks_the_sector(chooser):
    labels = np.full((S, A), G)
    labels[8, 0] = R
    goal = sector_centres(S)[8]
    c = chooser.choose(labels, goal, goal, goal)
    # The robot is wider than a sector that close: the neighbours 7 and 9 are blocked too.
    assert list(np.flatnonzero(c.blocked)) == [7, 8, 9]
    assert c.sector in (6, 10)


def test_clearance_wraps_around_and_can_be_switched_off(nav_config):
    labels = np.full((S, A), G)
    labels[0, 0] = R
    c = DirectionChooser(clearance_sectors=1).choose(labels, 0.0, 0.0, 0.0)
    assert list(np.flatnonzero(c.blocked)) == [0, 1, 31]
    c = DirectionChooser(clearance_sectors=0).choose(labels, 0.0, 0.0, 0.0)
    assert list(np.flatnonzero(c.blocked)) == [0]


def test_non_finite_goal_raises(chooser):
    with pytest.raises(ValueError, match='goal'):
        chooser.choose(np.full((S, A), G), float('nan'), 0.0, 0.0)


def test_bad_gains_raise():
    with pytest.raises(ValueError, match='k3'):
        DirectionChooser(k3=0.0)
