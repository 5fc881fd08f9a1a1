import math

import numpy as np
import pytest

from andabata_navigation.direction import (DirectionChooser, count_clear, drop_cells,
                                           sector_centres,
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


@pytest.fixture
def nav_chooser(nav_config):
    """The chooser with every rule of navigation.yaml, drop-offs included."""
    from andabata_navigation.polar_map import paper_radii
    c = nav_config['reactive_navigator']
    return DirectionChooser(c['k1'], c['k2'], c['k3'], c['k4'], c['blocked_annuli'],
                            c['clearance_sectors'], c['negative_annuli'],
                            c['negative_blocked_annuli'], c['drop_height'],
                            c['clearance_radius'], c['clearance_annuli'],
                            paper_radii(c['tau'], c['num_radii'], c['max_radius']),
                            c['obstacle_span'])


def test_drop_is_an_empty_cell_after_green_with_something_seen_beyond():
    labels = np.full((5, A), G)
    labels[0] = [G, G, E, E, R, G, G, G, G]      # ditch: shadow, then its far wall -> drop at 2
    labels[1] = [G, G, E, E, E, E, E, E, E]      # nothing beyond: a gap of the scan, no drop
    labels[2] = [E, G, G, G, G, G, G, G, G]      # empty first cell (own shadow): no green before
    labels[3] = [G, I, E, G, G, G, G, G, G]      # grey before the empty cell: no drop
    labels[4] = [G, G, G, G, G, G, E, G, G]      # beyond negative_annuli: not a drop
    drop = drop_cells(labels, negative_annuli=4)
    assert [list(np.flatnonzero(row)) for row in drop] == [[2], [], [], [], []]
    # Ground right after the gap: a blind spot of the scanner on an upslope, not a drop;
    # grey beyond counts like the red far wall.
    gaps = np.array([[G, E, G, G, G, G, G, G, G], [G, E, E, I, G, G, G, G, G]])
    assert [list(np.flatnonzero(row)) for row in drop_cells(gaps, 4)] == [[], [1]]
    n, stopped = count_clear(labels, drop)
    assert n[0] == 2 and stopped[0]              # the drop stops n(i) like red
    assert n[4] == 8 and not stopped[4]
    assert not drop_cells(labels, negative_annuli=0).any()   # 0 = the paper: no drops


def test_a_step_down_in_cell_height_is_a_drop_even_when_green():
    labels = np.full((3, A), G)
    heights = np.zeros((3, A))
    heights[0, 2:4] = -0.8          # ditch floor seen from close by: flat, green, 0.8 m down
    heights[1, :] = -0.2 * np.arange(A)   # steady downhill, 0.2 m per annulus: no drop
    heights[2, 1], heights[2, 2] = -0.25, -0.55   # 0.55 m over two annuli: a drop at 2
    drop = drop_cells(labels, 9, heights, drop_height=0.35)
    assert [list(np.flatnonzero(row)) for row in drop] == [[2, 3], [], [2]]
    assert not drop_cells(labels, 9, heights).any()   # no drop_height: labels only


def test_ditch_across_the_goal_blocks_near_sectors_and_goes_around(nav_chooser):
    labels = np.full((S, A), G)
    goal = sector_centres(S)[0]
    for s in (29, 30, 31, 0, 1, 2):               # a ditch 1.5 m ahead, across the goal line
        labels[s, 1:3] = E
        labels[s, 3] = R
    c = nav_chooser.choose(labels, goal, goal, goal)
    assert c.valid
    assert all(c.blocked[s] for s in (29, 30, 31, 0, 1, 2))
    assert c.sector not in (29, 30, 31, 0, 1, 2)
    # The paper's rule alone (empty never stops) would drive straight in.
    paper = DirectionChooser().choose(labels, goal, goal, goal)
    assert paper.sector == 0


def test_far_drop_is_avoided_by_cost_not_blocked(nav_chooser):
    labels = np.full((S, A), G)
    goal = 2.0 * math.pi / S          # on the edge of sectors 0 and 1: same goal match
    labels[0, 3] = E                  # drop at annulus 3 (3.2 m): beyond the blocking annuli
    labels[0, 4] = R                  # ... the ditch's far wall
    c = nav_chooser.choose(labels, goal, goal, goal)
    assert not c.blocked[0] and c.n[0] == 3
    assert c.sector == 1              # the fewer clear cells of sector 0 steer away


def test_bad_drop_parameters_raise():
    with pytest.raises(ValueError, match='negative_annuli'):
        DirectionChooser(negative_annuli=-1)
    with pytest.raises(ValueError, match='drop_height'):
        DirectionChooser(drop_height=0.0)


def clearance_chooser(**kw):
    from andabata_navigation.polar_map import paper_radii
    args = dict(blocked_annuli=0, clearance_sectors=0, clearance_radius=0.45, clearance_annuli=3,
                radii=paper_radii())
    args.update(kw)
    return DirectionChooser(**args)


def test_clearance_blocks_centre_lines_passing_too_close_to_a_near_obstacle():
    c = clearance_chooser()
    blocked = []
    for annulus in range(4):
        labels = np.full((S, A), G)
        labels[8, annulus] = R
        blocked.append(list(np.flatnonzero(c.choose(labels, 0.0, 0.0, 0.0).blocked)))
    # r = 0.73 m: centre lines within asin(0.45 / 0.73) = 38 deg of the cell's edge pass too close;
    # 1.51 m: 17 deg; 2.34 m: 11 deg; annulus 3 is beyond clearance_annuli.
    assert blocked == [list(range(5, 12)), list(range(6, 11)), [7, 8, 9], []]


def test_clearance_ignores_flat_red_and_counts_drops_from_the_green_cell_before():
    c = clearance_chooser(obstacle_span=0.3)
    labels = np.full((S, A), G)
    labels[8, 1] = R
    spans = np.full((S, A), 0.1)
    # Misclassified flat ground (span 0.1 m): n stops there, but nothing is blocked.
    ch = c.choose(labels, 0.0, 0.0, 0.0, spans=spans)
    assert not ch.blocked.any() and ch.n[8] == 1
    spans[8, 1] = 0.8                                   # a rock: tall
    assert list(np.flatnonzero(c.choose(labels, 0.0, 0.0, 0.0, spans=spans).blocked)) == \
        list(range(6, 11))
    # A drop at annulus 2 is judged from r_2 = 1.51 m (its green cell before may hold the edge).
    labels = np.full((S, A), G)
    labels[8, 2], labels[8, 3] = E, R
    drop_only = clearance_chooser(negative_annuli=4)
    assert list(np.flatnonzero(drop_only.choose(labels, 0.0, 0.0, 0.0).blocked)) == \
        list(range(6, 11))


def test_clearance_needs_radii_and_sane_values():
    with pytest.raises(ValueError, match='radii'):
        DirectionChooser(clearance_radius=0.45, clearance_annuli=3)
    with pytest.raises(ValueError, match='clearance_radius'):
        clearance_chooser(clearance_radius=-1.0)
    with pytest.raises(ValueError, match='obstacle_span'):
        clearance_chooser(obstacle_span=-0.1)
