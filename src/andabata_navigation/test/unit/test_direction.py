import math

import numpy as np
import pytest

from andabata_navigation.direction import (DirectionChooser, DirectionParams, blocked_lines,
                                           count_clear, drop_cells, drop_points, sector_centres,
                                           traversability, wrap_angle)
from andabata_navigation.labels import (CELL_EMPTY, CELL_INDEFINITE, CELL_NONTRAVERSABLE,
                                        CELL_TRAVERSABLE)

HALF_WIDTH = 0.33   # Andabata's footprint (test_footprint checks it against the URDF)
G, R, E, I = CELL_TRAVERSABLE, CELL_NONTRAVERSABLE, CELL_EMPTY, CELL_INDEFINITE
S, A = 32, 9


@pytest.fixture
def chooser(nav_config):
    c = nav_config['reactive_navigator']
    return DirectionChooser(DirectionParams(c['k1'], c['k2'], c['k3'], c['k4']))  # the paper's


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


def test_red_cells_alone_block_nothing_the_cost_steers(chooser):
    # The paper has no admissibility rule: red only stops n(i); obstacle points block.
    c = chooser.choose(np.full((S, A), R), 0.3, 0.0, 0.0)
    assert c.valid and not c.blocked.any()


def test_empty_map_goes_to_the_goal(chooser):
    c = chooser.choose(np.full((S, A), E), 1.0, 1.0, 1.0)
    assert c.valid and abs(wrap_angle(c.direction - 1.0)) < math.radians(5.7)


def test_non_finite_goal_raises(chooser):
    with pytest.raises(ValueError, match='goal'):
        chooser.choose(np.full((S, A), G), float('nan'), 0.0, 0.0)


def test_bad_gains_raise():
    with pytest.raises(ValueError, match='k3'):
        DirectionChooser(DirectionParams(0.15, 0.15, 0.0, 0.3))


@pytest.fixture
def nav_chooser(nav_config):
    """The chooser with every rule of navigation.yaml and Andabata's footprint."""
    from andabata_navigation.polar_map import paper_radii
    c = nav_config['reactive_navigator']
    return DirectionChooser(DirectionParams(
        c['k1'], c['k2'], c['k3'], c['k4'], HALF_WIDTH + c['footprint_padding'],
        c['clearance_reach'], c['lines_per_sector'], c['negative_annuli'],
        c['negative_blocked_annuli'], c['drop_height']),
        paper_radii(c['tau'], c['num_radii'], c['max_radius']))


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
    paper = DirectionChooser(DirectionParams(0.15, 0.15, 1.0, 0.3)).choose(labels, goal, goal,
                                                                           goal)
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
        DirectionChooser(DirectionParams(0.15, 0.15, 1.0, 0.3, negative_annuli=-1))
    with pytest.raises(ValueError, match='drop_height'):
        DirectionChooser(DirectionParams(0.15, 0.15, 1.0, 0.3, drop_height=0.0))
    with pytest.raises(ValueError, match='radii'):
        DirectionChooser(DirectionParams(0.15, 0.15, 1.0, 0.3, negative_blocked_annuli=1))




def posts(*xy_r):
    """Surface points of posts (x, y, radius) relative to the robot, every 2 cm."""
    out = []
    for x, y, r in xy_r:
        a = np.linspace(0, 2 * math.pi, max(int(2 * math.pi * r / 0.02), 8), endpoint=False)
        out.append(np.column_stack([x + r * np.cos(a), y + r * np.sin(a)]))
    return np.concatenate(out)


def test_blocked_lines_is_the_swept_corridor():
    lines = sector_centres(256)
    pts = np.array([[2.0, 0.5]])
    b = blocked_lines(pts, 256, 0.36, 2.5)
    # brute force: ahead (u > 0) and within the half width of the line
    u = pts[0, 0] * np.cos(lines) + pts[0, 1] * np.sin(lines)
    v = -pts[0, 0] * np.sin(lines) + pts[0, 1] * np.cos(lines)
    assert np.array_equal(b, (u > 0) & (np.abs(v) < 0.36))
    # beyond the reach it blocks nothing; beside the robot it blocks 90 deg either side
    assert not blocked_lines(np.array([[3.0, 0.0]]), 256, 0.36, 2.5).any()
    near = blocked_lines(np.array([[0.0, 0.3]]), 256, 0.36, 2.5)
    assert near[np.abs(wrap_angle(lines - math.pi / 2)) < math.pi / 2 - 0.02].all()
    assert not near[np.abs(wrap_angle(lines + math.pi / 2)) < math.pi / 2 - 0.02].any()
    # wrap-around at east: a point straight east blocks lines either side of 0
    east = blocked_lines(np.array([[1.0, 0.0]]), 256, 0.36, 2.5)
    assert east[0] and east[-1]


def test_robot_takes_a_gap_015_m_wider_than_its_footprint(nav_chooser):
    gap = 2 * HALF_WIDTH + 0.15
    labels = np.full((S, A), G)
    # a wall of posts 2 m ahead (east) with one gap of 0.81 m between post surfaces, whose
    # centre is 0.35 m left of the goal line; the goal is straight east
    r = 0.1
    wall = [(2.0, 0.35 + gap / 2 + r + k * 0.35, r) for k in range(8)]
    wall += [(2.0, 0.35 - gap / 2 - r - k * 0.35, r) for k in range(8)]
    c = nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=posts(*wall))
    assert c.valid
    # the chosen line passes the gap with the footprint clear of both posts
    y_at_wall = 2.0 * math.tan(c.direction)
    assert abs(y_at_wall - 0.35) < gap / 2 - HALF_WIDTH
    # a gap narrower than the footprint is not taken: the robot heads round the wall's end
    narrow = [(2.0, 0.35 + 0.3 + r + k * 0.35, r) for k in range(8)]
    narrow += [(2.0, 0.35 - 0.3 - r - k * 0.35, r) for k in range(8)]
    c = nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=posts(*narrow))
    assert not c.valid or math.cos(c.direction) <= 0 or \
        abs(2.0 * math.tan(c.direction) - 0.35) > 0.3 + 2 * r


def test_robot_drives_along_a_corridor_of_posts(nav_chooser):
    labels = np.full((S, A), G)
    walls = [(x, y, 0.1) for x in np.arange(-3.0, 3.0, 0.35) for y in (-1.6, 1.6)]
    goal = math.radians(20.0)     # the goal lies off the corridor's axis: it drives along it
    c = nav_chooser.choose(labels, goal, 0.0, 0.0, obstacles=posts(*walls))
    assert c.valid
    assert abs(c.direction) < math.radians(25)
    # the chosen line keeps the footprint off the walls within the reach
    s = np.linspace(0.0, 2.5, 50)
    p = posts(*walls)
    line = np.column_stack([s * math.cos(c.direction), s * math.sin(c.direction)])
    dist = np.min(np.hypot(p[None, :, 0] - line[:, None, 0], p[None, :, 1] - line[:, None, 1]))
    assert dist > HALF_WIDTH


def test_paper_choice_drives_into_the_post_the_footprint_rule_avoids(nav_chooser, chooser):
    labels = np.full((S, A), G)
    obstacle = posts((1.8, 0.25, 0.1))    # a post beside the goal line
    assert abs(chooser.choose(labels, 0.0, 0.0, 0.0).direction) < 0.1   # paper: straight on
    c = nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=obstacle)
    assert c.valid and abs(c.direction) > math.atan2(0.1, 1.8)
    assert blocked_lines(obstacle, 256, 0.36, 2.5)[[0, -1]].all()


def test_exclude_side_and_goal_weight(nav_chooser):
    labels = np.full((S, A), G)
    wall = posts(*[(2.0, y, 0.1) for y in np.arange(-2.0, 2.01, 0.3)])
    c = nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=wall)
    side = np.sign(wrap_angle(c.direction))
    other = nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=wall, exclude_side=side)
    assert other.valid and np.sign(wrap_angle(other.direction)) == -side
    # a weaker goal term lets the heading and previous direction win
    weak = nav_chooser.choose(np.full((S, A), G), 1.0, 0.0, 0.0, goal_weight=0.1)
    strong = nav_chooser.choose(np.full((S, A), G), 1.0, 0.0, 0.0)
    assert abs(weak.direction) < abs(strong.direction)


def test_lines_toward_a_visible_carrot_need_be_clear_only_as_far_as_it(nav_chooser, nav_config):
    # Posts 2 m off (within clearance_reach) straight ahead and in the middle of a sector
    # whose lines all lie beyond the band of the carrot's bearing (0).
    labels = np.full((S, A), G)
    band = nav_config['reactive_navigator']['route']['carrot_band']
    side = int(math.ceil(band / (2 * math.pi / S))) + 1
    a = (side + 0.5) * 2 * math.pi / S
    ahead = posts((2.0, 0.0, 0.1), (2.0 * math.cos(a), 2.0 * math.sin(a), 0.1))
    full = nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=ahead)
    assert np.isinf(full.j[[0, side, S - 1]]).all()
    near = nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=ahead, carrot_reach=1.5,
                              carrot_band=band)
    assert near.valid and abs(near.direction) <= band
    # Only the lines within the band of the carrot are shortened.
    assert np.isinf(near.j[side])
    # A carrot reach beyond clearance_reach changes nothing.
    assert np.isinf(nav_chooser.choose(labels, 0.0, 0.0, 0.0, obstacles=ahead,
                                       carrot_reach=10.0, carrot_band=band).j[0])


def test_drop_cells_become_obstacle_points_on_the_green_edge_before(nav_chooser):
    from andabata_navigation.polar_map import paper_radii
    radii = paper_radii()
    drop = np.zeros((S, A), dtype=bool)
    drop[0, 2] = True
    pts = drop_points(drop, radii, 3)
    assert pts.shape == (5, 2)
    assert np.allclose(np.hypot(*pts.T), radii[1])   # inner edge of annulus 1
    assert not drop_points(drop, radii, 2).size       # beyond negative_blocked_annuli


def test_all_blocked_gives_no_valid_direction(nav_chooser):
    ring = posts(*[(0.6 * math.cos(a), 0.6 * math.sin(a), 0.05)
                   for a in np.linspace(0, 2 * math.pi, 24, endpoint=False)])
    c = nav_chooser.choose(np.full((S, A), G), 0.3, 0.0, 0.0, obstacles=ring)
    assert not c.valid and c.sector == -1 and np.all(np.isinf(c.j))


def test_obstacle_within_the_turning_circle_forbids_sharp_turns(nav_config):
    c = nav_config['reactive_navigator']
    ch = DirectionChooser(DirectionParams(c['k1'], c['k2'], c['k3'], c['k4'], 0.36,
                                          c['clearance_reach'], 8, turn_radius=0.5,
                                          close_turn=c['close_turn']))
    trunk = posts((0.28, -0.48, 0.1))     # right front, inside the circle the corners sweep
    # the goal lies behind: without the rule it would turn in place into the trunk
    free = DirectionChooser(DirectionParams(c['k1'], c['k2'], c['k3'], c['k4'], 0.36,
                                            c['clearance_reach'], 8))
    assert abs(free.choose(np.full((S, A), G), 3.0, 0.0, 0.0, obstacles=trunk).direction) > 1.0
    chc = ch.choose(np.full((S, A), G), 3.0, 0.0, 0.0, obstacles=trunk)
    assert chc.valid and abs(chc.direction) <= c['close_turn']
    assert ch.tight(trunk) and not ch.tight(posts((1.0, 0.0, 0.1)))


def per_cell_drops(labels, negative_annuli, heights, drop_height):
    """drop_cells' definition (module docstring), one cell at a time."""
    num_sectors, num_annuli = labels.shape
    drop = np.zeros(labels.shape, dtype=bool)
    for s in range(num_sectors):
        for a in range(1, min(negative_annuli, num_annuli)):
            beyond = [c for c in labels[s, a + 1:] if c != E]
            if (labels[s, a] == E and labels[s, a - 1] == G and beyond
                    and beyond[0] != G):
                drop[s, a] = True
            h = heights[s]
            if h[a] < h[a - 1] - drop_height or (a >= 2 and h[a] < h[a - 2] - 1.5 * drop_height):
                drop[s, a] = True
    return drop


def per_sector_choice(labels, goal, heading, previous, k1, k2, k3, k4):
    """Eqs. (8)-(10) one sector at a time (the paper's rules: no admissibility, no drops)."""
    num_sectors = len(labels)
    width = 2.0 * math.pi / num_sectors
    n = []
    for row in labels:
        count = 0
        for c in row:
            if c == R:
                break
            count += c == G
        n.append(count)
    best, best_j = -1, math.inf
    for i in range(num_sectors):
        d = float(wrap_angle((i + 0.5) * width))
        g = (abs(float(wrap_angle(d - goal))) + k1 * abs(float(wrap_angle(d - heading)))
             + k2 * abs(float(wrap_angle(d - previous))))
        nn, np_ = n[(i + 1) % num_sectors], n[(i - 1) % num_sectors]
        t = k3 * (1 + n[i]) + k4 * (nn + np_ - abs(nn - np_))
        if g / t < best_j:
            best, best_j = i, g / t
    return best


def test_vectorised_choice_and_drops_equal_their_per_cell_definitions(chooser):
    rng = np.random.default_rng(11)
    with np.errstate(invalid='ignore'):
        for _ in range(200):
            labels = rng.choice([E, G, R, I], (S, A), p=rng.dirichlet(np.ones(4)))
            heights = np.where(rng.uniform(size=(S, A)) < 0.3, np.nan,
                               rng.normal(0.0, 0.3, (S, A)))
            negative_annuli = int(rng.integers(0, A + 2))
            assert np.array_equal(drop_cells(labels, negative_annuli, heights, 0.35),
                                  per_cell_drops(labels, negative_annuli, heights, 0.35))
            goal, heading, previous = rng.uniform(-math.pi, math.pi, 3)
            assert chooser.choose(labels, goal, heading, previous).sector == per_sector_choice(
                labels, goal, heading, previous, chooser.k1, chooser.k2, chooser.k3, chooser.k4)
