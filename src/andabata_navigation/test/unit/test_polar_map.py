import math

import numpy as np
import pytest

from andabata_navigation.labels import (CELL_EMPTY, CELL_INDEFINITE, CELL_NONTRAVERSABLE,
                                        CELL_TRAVERSABLE, POINT_INDEFINITE, POINT_NO_RETURN,
                                        POINT_NONE, POINT_NONTRAVERSABLE, POINT_TRAVERSABLE)
from andabata_navigation.polar_map import PolarMapBuilder, cell_corners, paper_radii

PAPER_RADII = [0.730, 1.510, 2.343, 3.232, 4.183, 5.198, 6.282, 7.441, 8.678, 10.000]


@pytest.fixture
def builder(nav_config):
    c = nav_config['reactive_navigator']
    return PolarMapBuilder(paper_radii(c['tau'], c['num_radii'], c['max_radius']),
                           c['num_sectors'], c['nontraversable_fraction'],
                           c['traversable_fraction'], c['overhang_height'],
                           c['step_height'], c['clearance_reach'])


def polar(center, bearing_deg, rng, z=0.0):
    b = math.radians(bearing_deg)
    return [center[0] + rng * math.cos(b), center[1] + rng * math.sin(b), z]


def test_radii_match_equation_7_to_1_mm(nav_config):
    c = nav_config['reactive_navigator']
    r = paper_radii(c['tau'], c['num_radii'], c['max_radius'])
    assert np.allclose(r, PAPER_RADII, atol=1e-3, rtol=0)
    assert r[0] == pytest.approx(0.73, abs=1e-3)  # r_1 ~ h, the scanner height


def test_bad_radii_rejected():
    with pytest.raises(ValueError, match='increasing'):
        PolarMapBuilder([1.0, 0.5, 2.0])
    with pytest.raises(ValueError, match='tau'):
        paper_radii(tau=1.0)


@pytest.mark.parametrize('bearing, rng, sector, annulus', [
    (5.0, 1.0, 0, 0),          # just north of east, first ring
    (95.0, 5.0, 8, 4),         # 95 deg: sector 8 spans [90, 101.25); [4.183, 5.198)
    (185.0, 9.9, 16, 8),       # just past west, outer ring
    (-5.0, 3.0, 31, 2),        # just south of east wraps to the last sector
    (269.0, 2.0, 23, 1),       # just before south
    (271.0, 2.0, 24, 1),       # just after south
])
def test_point_at_known_bearing_and_range_lands_in_its_cell(builder, bearing, rng, sector,
                                                            annulus):
    center = (12.3, -4.5)      # a map centred away from the origin: current robot position
    m = builder.build(np.array([polar(center, bearing, rng)]),
                      np.array([POINT_TRAVERSABLE]), center)
    assert m.point_counts[sector, annulus] == 1
    assert m.point_counts.sum() == 1
    assert m.labels[sector, annulus] == CELL_TRAVERSABLE


def test_sector_edges_fall_on_east_north_west_south(builder):
    center = (0.0, 0.0)
    pts = np.array([[4.5, 0.0, 0.0], [0.0, 4.5, 0.0], [-4.5, 0.0, 0.0], [0.0, -4.5, 0.0],
                    [-4.5, 1e-12, 0.0], [-4.5, -1e-12, 0.0], [4.5, -1e-12, 0.0]])
    # exactly on E, N, W, S; then just north of west, just south of west, just south of east
    cells = builder.cell_index(pts, center)
    assert list(cells // builder.num_annuli) == [0, 8, 16, 24, 15, 16, 31]


def test_central_circle_and_outside_are_not_mapped(builder):
    center = (1.0, 1.0)
    pts = np.array([polar(center, 30.0, 0.5), polar(center, 30.0, 10.5),
                    polar(center, 30.0, 0.0)])
    m = builder.build(pts, np.full(3, POINT_NONTRAVERSABLE), center)
    assert m.point_counts.sum() == 0
    assert np.all(m.labels == CELL_EMPTY)


def test_nan_points_are_ignored(builder):
    center = (0.0, 0.0)
    pts = np.array([polar(center, 10.0, 2.0), [np.nan, 1.0, 0.0], [1.0, np.inf, 0.0],
                    [np.nan, np.nan, np.nan]])
    m = builder.build(pts, np.full(4, POINT_TRAVERSABLE), center)
    assert m.point_counts.sum() == 1


def test_map_is_centred_at_the_given_position(builder):
    pts = np.array([polar((0.0, 0.0), 50.0, 2.0)])
    at_origin = builder.build(pts, np.array([POINT_TRAVERSABLE]), (0.0, 0.0))
    moved = builder.build(pts, np.array([POINT_TRAVERSABLE]), (3.0, 0.5))  # now at 149 deg, 2.0 m
    assert at_origin.point_counts[4, 1] == 1
    assert moved.point_counts[13, 1] == 1


def cell_of(builder, counts):
    """Label of one cell filled with {label: count} points."""
    center = (0.0, 0.0)
    labels = np.concatenate([np.full(n, lab) for lab, n in counts.items()])
    pts = np.array([polar(center, 50.0, 4.5)] * len(labels))
    m = builder.build(pts, labels, center)
    return m.labels[4, 4]


@pytest.mark.parametrize('counts, expected', [
    ({POINT_NONTRAVERSABLE: 3, POINT_TRAVERSABLE: 17}, CELL_NONTRAVERSABLE),   # exactly 15 %
    ({POINT_NONTRAVERSABLE: 14, POINT_TRAVERSABLE: 86}, CELL_TRAVERSABLE),     # 14 % red
    ({POINT_TRAVERSABLE: 17, POINT_INDEFINITE: 3}, CELL_INDEFINITE),           # 85 %: not more
    ({POINT_TRAVERSABLE: 18, POINT_INDEFINITE: 2}, CELL_TRAVERSABLE),          # 90 %
    ({POINT_TRAVERSABLE: 171, POINT_INDEFINITE: 29}, CELL_TRAVERSABLE),        # 85.5 %
    ({POINT_NONTRAVERSABLE: 29, POINT_INDEFINITE: 171}, CELL_INDEFINITE),      # 14.5 % red
    ({POINT_INDEFINITE: 5}, CELL_INDEFINITE),
    ({POINT_TRAVERSABLE: 1}, CELL_TRAVERSABLE),
])
def test_15_and_85_percent_rules_at_their_edges(builder, counts, expected):
    assert cell_of(builder, counts) == expected


def test_one_in_seven_nontraversable_is_red(builder):
    # 1/7 = 14.29 % < 15 %: not red; 6/7 = 85.7 % > 85 %: green.
    assert cell_of(builder, {POINT_NONTRAVERSABLE: 1, POINT_TRAVERSABLE: 6}) == CELL_TRAVERSABLE


def test_unlabelled_points_do_not_count(builder):
    assert cell_of(builder, {POINT_NONE: 10, POINT_TRAVERSABLE: 1}) == CELL_TRAVERSABLE


def test_vectorised_equals_per_point_definition(builder):
    rng = np.random.default_rng(3)
    center = (3.0, -2.0)
    n = 5000
    pts = np.column_stack([rng.uniform(-12, 12, n) + center[0], rng.uniform(-12, 12, n) + center[1],
                           rng.normal(0, 0.3, n)])
    labels = rng.choice([POINT_TRAVERSABLE, POINT_NONTRAVERSABLE, POINT_INDEFINITE], n,
                        p=[0.8, 0.1, 0.1])
    m = builder.build(pts, labels, center)
    counts = np.zeros_like(m.point_counts)
    for (x, y, _), lab in zip(pts, labels):
        r = math.hypot(x - center[0], y - center[1])
        if not builder.radii[0] <= r < builder.radii[-1]:
            continue
        a = max(k for k in range(builder.num_annuli) if builder.radii[k] <= r)
        s = int((math.degrees(math.atan2(y - center[1], x - center[0])) % 360.0) // 11.25)
        counts[s, a] += 1
    assert np.array_equal(counts, m.point_counts)


def test_bad_shapes_raise_clear_errors(builder):
    with pytest.raises(ValueError, match='labels must be shaped'):
        builder.build(np.zeros((3, 3)), np.zeros(2), (0.0, 0.0))
    with pytest.raises(ValueError, match='points must be shaped'):
        builder.build(np.zeros(3), np.zeros(3), (0.0, 0.0))
    with pytest.raises(ValueError, match='centre'):
        builder.build(np.zeros((1, 3)), np.zeros(1), (np.nan, 0.0))


def test_cell_corners_shape_and_radii(builder):
    c = cell_corners(builder.radii, 32, steps=2)
    assert c.shape == (32, 9, 6, 2)
    assert np.hypot(*c[5, 3, 0]) == pytest.approx(builder.radii[3])
    assert np.hypot(*c[5, 3, -1]) == pytest.approx(builder.radii[4])


def test_cells_unseen_by_the_scan_take_the_previous_scans_points(builder):
    center = (0.0, 0.0)
    now = np.array([polar(center, 5.0, 1.0), polar(center, 5.0, 2.0)])
    before = np.array([polar(center, 5.0, 1.1), polar(center, 5.0, 3.0),
                       polar(center, 95.0, 1.0)])
    m = builder.build(now, np.array([POINT_TRAVERSABLE] * 2), center,
                      fallback=(before, np.array([POINT_NONTRAVERSABLE] * 3)))
    # Seen now: the current scan alone decides (the old red point of cell (0, 0) is ignored).
    assert m.labels[0, 0] == CELL_TRAVERSABLE and m.point_counts[0, 0] == 1
    assert m.labels[0, 1] == CELL_TRAVERSABLE
    # Unseen now (a gap of the scan): the previous scan fills them.
    assert m.labels[0, 2] == CELL_NONTRAVERSABLE and m.labels[8, 0] == CELL_NONTRAVERSABLE
    # Unseen by both: still empty.
    assert m.labels[16, 0] == CELL_EMPTY
    plain = builder.build(now, np.array([POINT_TRAVERSABLE] * 2), center)
    assert plain.labels[0, 2] == CELL_EMPTY and plain.labels[8, 0] == CELL_EMPTY


def test_cell_heights_are_the_mean_z_of_their_points(builder):
    center = (1.0, 2.0)
    pts = np.array([polar(center, 5.0, 1.0, 0.1), polar(center, 5.0, 1.2, 0.3),
                    polar(center, 5.0, 2.0, -0.8)])
    m = builder.build(pts, np.array([POINT_TRAVERSABLE, POINT_INDEFINITE, POINT_TRAVERSABLE]),
                      center)
    assert m.heights[0, 0] == pytest.approx(0.2)
    assert m.heights[0, 1] == pytest.approx(-0.8)
    assert np.isnan(m.heights[1, 0])
    flat = builder.build(pts[:, :2], np.array([POINT_TRAVERSABLE] * 3), center)
    assert np.all(np.isnan(flat.heights))


def test_obstacle_points_stand_above_their_ground_and_below_the_overhang(builder):
    center = (1.0, 2.0, 0.1)
    ground = [polar(center, b, r, 0.1) for b in (5.0, 50.0, 95.0, 185.0)
              for r in (1.0, 1.2, 1.4, 2.0)]
    pts = np.array(ground + [
        polar(center, 5.0, 1.3, 0.12),   # misclassified ground: on the ground, no obstacle
        polar(center, 5.0, 1.3, 0.9),    # a post: 0.8 m above the ground
        polar(center, 50.0, 1.3, 0.5),   # a low bough at 0.4 m: an obstacle
        polar(center, 95.0, 1.3, 3.0),   # canopy 2.9 m up: the robot drives under
        polar(center, 185.0, 3.0, 0.9),  # beyond clearance_reach (2.5 m)
        polar(center, 140.0, 0.5, 0.6),  # inside r_1: against the robot's own ground (z 0.1)
        polar(center, 140.0, 0.5, 0.15),
        polar(center, 50.0, 1.45, -0.3)])  # the wall of a ditch, 0.4 m below: an obstacle
    labels = np.array([POINT_TRAVERSABLE] * len(ground) + [POINT_NONTRAVERSABLE] * 8)
    m = builder.build(pts, labels, center)
    assert builder.step_height == pytest.approx(0.2)
    assert builder.overhang_height == pytest.approx(1.5)
    expect = np.array([pts[len(ground) + k, :2] for k in (1, 2, 5, 7)]) - center[:2]
    assert sorted(map(tuple, np.round(m.obstacles, 6))) == sorted(map(tuple, np.round(expect, 6)))


def test_no_return_points_are_red_and_obstacles_at_ground_level(builder):
    # A puddle 1.3 m east among ground points: its no-return points lie on the expected ground.
    center = (0.0, 0.0, 0.0)
    ground = [polar(center, 5.0, r, 0.0) for r in np.linspace(0.8, 1.45, 9)]
    puddle = [polar(center, 5.0, 1.3, 0.0), polar(center, 5.0, 1.35, 0.0)]
    pts = np.array(ground + puddle)
    labels = np.array([POINT_TRAVERSABLE] * len(ground) + [POINT_NO_RETURN] * len(puddle))
    m = builder.build(pts, labels, center)
    sector, annulus = np.unravel_index(builder.cell_index(pts[-1:], center)[0], m.labels.shape)
    assert m.labels[sector, annulus] == CELL_NONTRAVERSABLE   # 2 of 11 points: >= 15 % red
    assert m.nontraversable_counts[sector, annulus] == len(puddle)
    assert np.allclose(sorted(map(tuple, m.obstacles)), sorted(map(tuple, pts[-2:, :2])))
    # Without them the same cell is green and holds no obstacle.
    dry = builder.build(pts[:len(ground)], labels[:len(ground)], center)
    assert dry.labels[sector, annulus] == CELL_TRAVERSABLE
    assert dry.obstacles.shape == (0, 2)


def test_obstacles_on_a_slope_take_the_ground_of_the_cell_inside(builder):
    center = (0.0, 0.0, 0.0)
    # an upslope: the ground of cell (0, 1) is 0.5 m up, its traversable points say so
    pts = np.array([polar(center, 5.0, 1.0, 0.1), polar(center, 5.0, 1.8, 0.5),
                    polar(center, 5.0, 1.9, 0.6),          # red ground on the slope
                    polar(center, 95.0, 1.0, 0.1),
                    polar(center, 95.0, 1.9, 0.6)])        # no ground in that cell: 0.1 below
    labels = np.array([POINT_TRAVERSABLE, POINT_TRAVERSABLE, POINT_NONTRAVERSABLE,
                       POINT_TRAVERSABLE, POINT_NONTRAVERSABLE])
    m = builder.build(pts, labels, center)
    assert np.allclose(m.obstacles, [pts[4, :2]])


def test_points_below_the_ground_move_to_where_their_ray_crossed_it(builder):
    # A ditch 0.64 m deep whose near rim lies 1.0 m east:
    # the scan holds its floor and far wall, 2.0-2.4 m out; the rays crossed the ground over
    # the hole, h r / (h + d) from the robot, h = 0.73 m the scanner above that ground.
    center = (0.0, 0.0, 0.2)
    ground = [polar(center, 5.0, r, 0.2) for r in (0.8, 0.9, 1.0)]
    ditch = [polar(center, 5.0, r, 0.2 - 0.64) for r in (2.0, 2.2)] + \
        [polar(center, 5.0, 2.4, 0.2 - 0.3)]
    post = [polar(center, 5.0, 2.3, 0.9)]
    pts = np.array(ground + ditch + post)
    labels = np.array([POINT_TRAVERSABLE] * 3 + [POINT_NONTRAVERSABLE] * 4)
    rays = PolarMapBuilder(builder.radii, step_height=0.2, obstacle_range=2.5,
                           sensor_height=0.73)
    r = np.hypot(*rays.build(pts, labels, center).obstacles.T)
    expect = [0.73 * 2.0 / 1.37, 0.73 * 2.2 / 1.37, 0.73 * 2.4 / 1.03, 2.3]  # post: as it is
    assert sorted(r) == pytest.approx(sorted(expect))
    assert all(x > 1.0 for x in r)   # over the hole, never on the ground before its rim
    # Without the scanner's height the floor points are obstacles where they lie.
    r = np.hypot(*builder.build(pts, labels, center).obstacles.T)
    assert sorted(r) == pytest.approx([2.0, 2.2, 2.3, 2.4])


def test_obstacle_range_and_heights_are_checked(builder):
    with pytest.raises(ValueError, match='step_height'):
        PolarMapBuilder(builder.radii, overhang_height=0.5, step_height=0.6)
    with pytest.raises(ValueError, match='obstacle_range'):
        PolarMapBuilder(builder.radii, obstacle_range=20.0)
    with pytest.raises(ValueError, match='sensor_height'):
        PolarMapBuilder(builder.radii, sensor_height=float('nan'))
    off = PolarMapBuilder(builder.radii)
    m = off.build(np.array([[1.0, 0.0, 1.0]]), np.array([POINT_NONTRAVERSABLE]), (0.0, 0.0, 0))
    assert m.obstacles.shape == (0, 2)


def per_point_map(points, labels, center, radii, num_sectors, nontraversable_fraction=0.15,
                  traversable_fraction=0.85):
    """The map's definition, one point and one cell at a time (counts and cell labels)."""
    num_annuli = len(radii) - 1
    counts = np.zeros((num_sectors, num_annuli, 5), dtype=int)
    for (x, y), lab in zip(np.asarray(points)[:, :2].tolist(), labels.tolist()):
        r = math.hypot(x - center[0], y - center[1])
        if not (math.isfinite(r) and radii[0] <= r < radii[-1]):
            continue
        a = max(k for k in range(num_annuli) if radii[k] <= r)
        bearing = math.atan2(y - center[1], x - center[0]) % (2.0 * math.pi)
        s = min(int(bearing / (2.0 * math.pi / num_sectors)), num_sectors - 1)
        counts[s, a, POINT_NONTRAVERSABLE if lab == POINT_NO_RETURN else lab] += 1
    total = counts[..., [POINT_TRAVERSABLE, POINT_NONTRAVERSABLE, POINT_INDEFINITE]].sum(-1)
    cells = np.full(total.shape, CELL_EMPTY)
    for s, a in zip(*np.nonzero(total)):
        if counts[s, a, POINT_NONTRAVERSABLE] >= nontraversable_fraction * total[s, a]:
            cells[s, a] = CELL_NONTRAVERSABLE
        elif counts[s, a, POINT_TRAVERSABLE] > traversable_fraction * total[s, a]:
            cells[s, a] = CELL_TRAVERSABLE
        else:
            cells[s, a] = CELL_INDEFINITE
    return total, cells


@pytest.mark.parametrize('num_sectors, radii', [
    (32, PAPER_RADII), (8, PAPER_RADII), (64, PAPER_RADII), (12, PAPER_RADII),
    (248, list(np.linspace(0.5, 10.0, 71))), (256, list(np.linspace(0.5, 10.0, 71)))])
def test_fast_sectors_give_the_per_point_cells_on_random_scans(num_sectors, radii):
    # The sector comes from tangents and a table, not arctan2 (12 and 256: arctan2), the
    # annulus from counted radii (70 annuli: not in uint8): the same cells.
    builder = PolarMapBuilder(radii, num_sectors)
    rng = np.random.default_rng(num_sectors)
    for _ in range(4):
        n = 4000
        center = rng.uniform(-5.0, 5.0, 2)
        pts = np.column_stack([center + rng.normal(0.0, rng.uniform(1.0, 8.0), (n, 2)),
                               rng.normal(0.0, 0.3, n)])
        pts[rng.choice(n, 20, replace=False)] = np.nan
        labels = rng.choice([POINT_NONE, POINT_TRAVERSABLE, POINT_NONTRAVERSABLE,
                             POINT_INDEFINITE, POINT_NO_RETURN], n, p=[0.05, 0.7, 0.1, 0.1, 0.05])
        m = builder.build(pts, labels, center)
        total, cells = per_point_map(pts, labels, center, radii, num_sectors)
        assert np.array_equal(m.point_counts, total)
        assert np.array_equal(m.labels, cells)


@pytest.mark.parametrize('num_sectors', [32, 8])
def test_points_on_and_next_to_sector_edges_keep_their_arctan2_sector(num_sectors):
    # Within 1e-9 of an edge (axes and diagonals included) the sector is arctan2's: exactly
    # the cells of the arctan2 formula, edge by edge.
    builder = PolarMapBuilder(PAPER_RADII, num_sectors)
    edge = np.arange(num_sectors) * (2.0 * math.pi / num_sectors)
    bearing = (edge[:, None] + np.array([0.0, -1e-13, 1e-13, -1e-9, 1e-9, -1e-6, 1e-6])).ravel()
    rng = np.repeat([[0.8], [3.0], [9.5]], bearing.size, axis=1).ravel()
    dx, dy = rng * np.cos(np.tile(bearing, 3)), rng * np.sin(np.tile(bearing, 3))
    lattice = np.array([[x, y] for x in range(-6, 7) for y in range(-6, 7) if x or y], float)
    dx, dy = np.concatenate([dx, lattice[:, 0]]), np.concatenate([dy, lattice[:, 1]])
    sector = ((np.arctan2(-dy, -dx) + np.pi) * (num_sectors / (2.0 * math.pi))).astype(int)
    sector = np.minimum(sector, num_sectors - 1)
    cells = builder.cell_index(np.column_stack([dx, dy]), (0.0, 0.0))
    mapped = cells >= 0
    assert mapped.sum() > 0.9 * mapped.size
    assert np.array_equal(cells[mapped] // builder.num_annuli, sector[mapped])
