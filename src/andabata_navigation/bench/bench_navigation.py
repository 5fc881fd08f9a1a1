"""Benchmark of the polar map and the direction choice on a 32,000-point classified scan.

  .venv/bin/python3 src/andabata_navigation/bench/bench_navigation.py --out FILE

Writes one flat JSON object: navigation.map_ms (cells and obstacle points),
navigation.direction_ms (footprint rule over 512 lines with the turning circle and the swept
arc as reactive_navigator configures them, J = G / T; medians, vectorised core), beside it
navigation.direction_straight_ms (the same without the swept arc) and, measured in the same
run, navigation.baseline_map_ms and navigation.baseline_direction_ms (straightforward
per-point / per-cell Python loops);
navigation.parse_ms is the PointCloud2 -> numpy conversion the node does first;
navigation.route_ms: the route planner (once per map) on the obstacle points of 36 scans
(max_age) seen along a 10 m drive, beside navigation.baseline_route_ms (the same Dijkstra with
heapq in Python on the same blocked grid);
navigation.map_direction_ms: the map and the direction (with the swept arc, as direction_ms)
of one scan measured together: issue 13's "map + direction <= 2 ms median for a 32k-point
scan".
Times are the thread's CPU time (time.thread_time), medians: a host loaded by other processes
does not inflate them (on an idle host they equal the wall time).
"""
import argparse
import heapq
import json
import math
import os
import statistics
import sys
import time

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from std_msgs.msg import Header  # noqa: E402

from andabata_msgs.cloud_arrays import classified_cloud, classified_points  # noqa: E402
from andabata_navigation.direction import DirectionChooser, DirectionParams  # noqa: E402
from andabata_navigation.labels import (CELL_EMPTY, CELL_INDEFINITE,  # noqa: E402
                                        CELL_NONTRAVERSABLE, CELL_TRAVERSABLE,
                                        POINT_INDEFINITE, POINT_NONTRAVERSABLE,
                                        POINT_TRAVERSABLE)
from andabata_navigation.footprint import (circumradius, footprint_from_urdf,  # noqa: E402
                                           half_width, sensor_height)
from andabata_navigation.polar_map import PolarMapBuilder, paper_radii  # noqa: E402
from andabata_navigation.route import RouteParams, RoutePlanner  # noqa: E402
from andabata_navigation.swept_arc import SweptArc, SweptArcParams  # noqa: E402


def scan(n=32000, seed=1):
    """A natural-looking classified scan: ground to 12 m, denser near the scanner, rocks and
    trees as nontraversable clusters, some indefinite points and a few NaN returns."""
    rng = np.random.default_rng(seed)
    r = 12.0 * rng.uniform(0.0, 1.0, n) ** 0.8
    a = rng.uniform(-math.pi, math.pi, n)
    pts = np.column_stack([r * np.cos(a), r * np.sin(a), rng.normal(0.0, 0.05, n)])
    labels = rng.choice([POINT_TRAVERSABLE, POINT_INDEFINITE], n, p=[0.95, 0.05])
    centres = rng.uniform(-10, 10, (12, 2))
    near = np.min(np.hypot(pts[:, None, 0] - centres[None, :, 0],
                           pts[:, None, 1] - centres[None, :, 1]), axis=1) < 1.0
    labels[near] = POINT_NONTRAVERSABLE
    pts[near, 2] += rng.uniform(0.0, 1.2, near.sum())   # rocks and trees stand up
    # a wall of posts 1.5 m from the robot and 12 % of the ground misclassified nontraversable
    # (the runtime classifier's false red): obstacle points for the footprint rule
    wall = rng.choice(n, 1500, replace=False)
    pts[wall, 0] = 0.3 + 1.5 + rng.normal(0.0, 0.05, wall.size)
    pts[wall, 1] = rng.uniform(-3.0, 1.0, wall.size)
    pts[wall, 2] = rng.uniform(0.0, 1.5, wall.size)
    labels[wall] = POINT_NONTRAVERSABLE
    # a post 0.8 m to the right front of the robot (heading 0.8 rad): within the swept arc's reach
    post = rng.choice(n, 60, replace=False)
    pts[post, :2] = (np.array([0.3 + 0.8 * math.cos(0.3), -0.2 + 0.8 * math.sin(0.3)])
                     + rng.normal(0.0, 0.03, (post.size, 2)))
    pts[post, 2] = rng.uniform(0.0, 1.0, post.size)
    labels[post] = POINT_NONTRAVERSABLE
    labels[rng.uniform(size=n) < 0.12] = POINT_NONTRAVERSABLE
    pts[rng.choice(n, 100, replace=False)] = np.nan
    return pts + np.array([2.0, -1.0, 0.0]), labels.astype(np.uint32)


def baseline_map(points, labels, center, radii, num_sectors):
    """Per-point loop: what the map costs without numpy vectorisation."""
    num_annuli = len(radii) - 1
    width = 2.0 * math.pi / num_sectors
    total = [[0] * num_annuli for _ in range(num_sectors)]
    trav = [[0] * num_annuli for _ in range(num_sectors)]
    nontrav = [[0] * num_annuli for _ in range(num_sectors)]
    for (x, y, _), lab in zip(points.tolist(), labels.tolist()):
        if not (math.isfinite(x) and math.isfinite(y)):
            continue
        dx, dy = x - center[0], y - center[1]
        r = math.hypot(dx, dy)
        if not radii[0] <= r < radii[-1]:
            continue
        a = 0
        while radii[a + 1] <= r:
            a += 1
        s = min(int((math.atan2(dy, dx) % (2.0 * math.pi)) / width), num_sectors - 1)
        total[s][a] += 1
        if lab == POINT_TRAVERSABLE:
            trav[s][a] += 1
        elif lab == POINT_NONTRAVERSABLE:
            nontrav[s][a] += 1
    cells = [[CELL_EMPTY] * num_annuli for _ in range(num_sectors)]
    for s in range(num_sectors):
        for a in range(num_annuli):
            t = total[s][a]
            if t == 0:
                continue
            if 100 * nontrav[s][a] >= 15 * t:
                cells[s][a] = CELL_NONTRAVERSABLE
            elif 100 * trav[s][a] > 85 * t:
                cells[s][a] = CELL_TRAVERSABLE
            else:
                cells[s][a] = CELL_INDEFINITE
    return cells


def baseline_direction(cells, goal, heading, previous, k1, k2, k3, k4):
    """Per-sector loop of eqs. (8)-(10), without the admissibility rule."""
    ns = len(cells)
    width = 2.0 * math.pi / ns
    wrap = lambda a: (a + math.pi) % (2.0 * math.pi) - math.pi  # noqa: E731
    n = []
    for row in cells:
        count = 0
        for c in row:
            if c == CELL_NONTRAVERSABLE:
                break
            count += c == CELL_TRAVERSABLE
        n.append(count)
    best, best_j = -1, math.inf
    for i in range(ns):
        d = wrap((i + 0.5) * width)
        g = abs(wrap(d - goal)) + k1 * abs(wrap(d - heading)) + k2 * abs(wrap(d - previous))
        nn, np_ = n[(i + 1) % ns], n[(i - 1) % ns]
        t = k3 * (1 + n[i]) + k4 * (nn + np_ - abs(nn - np_))
        if g / t < best_j:
            best, best_j = i, g / t
    return best


def baseline_route(blocked, start):
    """Path lengths [cells] from start (row, col) over the free cells, 8-connected: heapq."""
    h, w = blocked.shape
    dist = {start: 0.0}
    todo = [(0.0, start)]
    while todo:
        d, (r, c) = heapq.heappop(todo)
        if d > dist[(r, c)]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if (dr or dc) and 0 <= rr < h and 0 <= cc < w and not blocked[rr, cc]:
                    nd = d + math.hypot(dr, dc)
                    if nd < dist.get((rr, cc), math.inf):
                        dist[(rr, cc)] = nd
                        heapq.heappush(todo, (nd, (rr, cc)))
    return dist


def route_case(c, footprint, pts, labels):
    """A route planner holding the obstacle points of one scan seen every 0.28 m of a 10 m
    drive east (36 scans), the robot at its end and the goal 20 m on."""
    params = RouteParams.from_dict(dict(c['route'], enabled=True))
    pad = c['footprint_padding']
    planner = RoutePlanner(params, half_width(footprint) + pad, circumradius(footprint) + pad)
    builder = PolarMapBuilder(paper_radii(c['tau'], c['num_radii'], c['max_radius']),
                              c['num_sectors'], c['nontraversable_fraction'],
                              c['traversable_fraction'], c['overhang_height'],
                              c['step_height'], max(c['clearance_reach'], params.range))
    obstacles = builder.build(pts, labels, (0.0, 0.0, 0.0)).obstacles
    for k, x in enumerate(np.linspace(-10.0, 0.0, 36)):
        planner.remember(k, 3.3 * k, 3.3 * k, (x, 0.0), obstacles)
    return planner, (0.0, 0.0), (20.0, 3.0)


def median_ms(fn, repeats):
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.thread_time()
        fn()
        times.append((time.thread_time() - t0) * 1e3)
    return statistics.median(times)


def alternating_median_ms(fns, repeats):
    """Medians of fns called in turn: on a loaded host, both see the same load."""
    for fn in fns:
        fn()  # warm-up
    times = [[] for _ in fns]
    for _ in range(repeats):
        for fn, t in zip(fns, times):
            t0 = time.thread_time()
            fn()
            t.append((time.thread_time() - t0) * 1e3)
    return [statistics.median(t) for t in times]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', required=True, help='JSON file to write')
    parser.add_argument('--repeats', type=int, default=200)
    args = parser.parse_args()
    with open(os.path.join(HERE, '..', 'config', 'navigation.yaml')) as f:
        config = yaml.safe_load(f)
    with open(os.path.join(HERE, '..', '..', 'andabata_description', 'config', 'robot.yaml')) as f:
        robot = yaml.safe_load(f)['robot']
    c, s = config['reactive_navigator'], config['steering_node']
    radii = paper_radii(c['tau'], c['num_radii'], c['max_radius'])
    # as reactive_navigator: obstacle points out to the route's range when it is on
    reach = max(c['clearance_reach'], c['route']['range'] if c['route']['enabled'] else 0.0)
    with open(os.path.join(HERE, '..', '..', 'andabata_description', 'urdf', 'andabata.urdf')) as f:
        urdf = f.read()
    footprint = footprint_from_urdf(urdf)
    builder = PolarMapBuilder(radii, c['num_sectors'], c['nontraversable_fraction'],
                              c['traversable_fraction'], c['overhang_height'],
                              c['step_height'], reach,
                              sensor_height(urdf, c['sensor_frame']))
    pad = c['footprint_padding']
    arc = SweptArc(footprint, robot['y_icr'], robot['v_max'],
                   SweptArcParams(c['swept_arc']['horizon'], c['swept_arc']['step'], pad,
                                  s['g'], s['slow_turns'], c['swept_arc']['resolution']))
    choosers = [DirectionChooser(DirectionParams.from_dict(c, footprint), radii, a)
                for a in (arc, None)]
    pts, labels = scan()
    center = (2.3, -0.8, 0.0)
    grid = builder.build(pts, labels, center)
    base_cells = baseline_map(pts, labels, center[:2], radii.tolist(), c['num_sectors'])
    if not np.array_equal(np.array(base_cells), grid.labels):
        sys.exit('bench: baseline and vectorised maps differ')
    goal, heading, prev = 1.0, 0.8, 0.9
    cloud = classified_cloud(pts, labels, Header())
    args_dir = (goal, heading, prev, c['k1'], c['k2'], c['k3'], c['k4'])
    result = {
        'navigation.map_ms': median_ms(lambda: builder.build(pts, labels, center), args.repeats),
        'navigation.baseline_map_ms': median_ms(
            lambda: baseline_map(pts, labels, center[:2], radii.tolist(), c['num_sectors']),
            max(5, args.repeats // 20)),
        'navigation.baseline_direction_ms': median_ms(
            lambda: baseline_direction(base_cells, *args_dir), args.repeats),
        'navigation.parse_ms': median_ms(lambda: classified_points(cloud), args.repeats),
        'navigation.scan_points': int(len(pts)),
        'navigation.obstacle_points': int(len(grid.obstacles)),
    }
    result['navigation.direction_ms'], result['navigation.direction_straight_ms'] = \
        alternating_median_ms([lambda ch=ch: ch.choose(grid.labels, goal, heading, prev,
                                                       grid.ground, grid.obstacles,
                                                       speed=s['v_sp']) for ch in choosers],
                              args.repeats)
    planner, robot, goal_xy = route_case(c, footprint, pts, labels)
    blocked = planner.grid(robot)[1]   # the baseline: lengths only (near_cost 0)
    half = blocked.shape[0] // 2
    result['navigation.route_ms'] = median_ms(lambda: planner.plan(robot, goal_xy),
                                              args.repeats)
    result['navigation.route_cells'] = int(blocked.size)
    result['navigation.baseline_route_ms'] = median_ms(
        lambda: baseline_route(blocked, (half, half)), max(3, args.repeats // 40))

    def map_and_direction():
        m = builder.build(pts, labels, center)
        return choosers[0].choose(m.labels, goal, heading, prev, m.ground, m.obstacles,
                                  speed=s['v_sp'])
    result['navigation.map_direction_ms'] = median_ms(map_and_direction, args.repeats)
    result['navigation.map_speedup'] = (result['navigation.baseline_map_ms']
                                        / result['navigation.map_ms'])
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2, sort_keys=True)
    print(json.dumps(result, indent=2, sort_keys=True))


if __name__ == '__main__':
    main()
