#!/usr/bin/env python3
"""Figure of the route (README, "Route"): one clutter world from above with a mission without
the route (before) and one with it (now), and the route replayed from the second run's log.

Record both runs (synchronous simulator; --cloud-stride 1 keeps every classified cloud for the
replay), then draw:

    W=$(mktemp -d); rosrun andabata_bullet_sim generate_world --kind clutter --seed 6 \\
        --out $W/clutter_6.yaml                 # a TUNING seed; its goal: the world's `goal`
    rosrun andabata_bringup run_mission --world $W/clutter_6.yaml --mission MISSION --seed 6 \\
        --rtf 0 --sync --keep-going --out $W/before --launch OFF
    rosrun andabata_bringup run_mission ... --cloud-stride 1 --out $W/now   # route on: shipped
    .venv/bin/python3 src/andabata_navigation/bench/figure_route.py --world $W/clutter_6.yaml \\
        --before $W/before --now $W/now --at 40 --out src/andabata_navigation/doc/route.png

(OFF: a launch file that includes mission.launch and sets /reactive_navigator/route/enabled
false; MISSION: one waypoint at the world's `goal`, as bench_missions writes it.) The replay
builds each logged cloud's polar map at the robot's logged position (navigation.yaml's
parameters), feeds its obstacle points to a RoutePlanner as reactive_navigator does, and plans
from the robot's position at sim time --at [s after the start]: the remembered obstacle points,
the dilated cells, the path and its carrot (a visible carrot: an arrow as long as its reach)
are drawn in the world frame.
"""
import argparse
import json
import math
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from andabata_bringup.figures import _world_axes  # noqa: E402
from andabata_bringup.mission_log import MissionLog  # noqa: E402
from andabata_bringup.world_view import load_world_view  # noqa: E402
from andabata_navigation.footprint import (circumradius, footprint_from_urdf,  # noqa: E402
                                           half_width)
from andabata_navigation.polar_map import PolarMapBuilder, paper_radii  # noqa: E402
from andabata_navigation.route import RouteParams, RoutePlanner  # noqa: E402


def outcome(folder):
    with open(os.path.join(folder, 'metrics.json')) as f:
        m = json.load(f)
    text = 'reached' if m['success'] else m['reason'].split(':')[0]
    return text + (', %d contacts' % m['collisions'] if m['collisions'] else ', no contact')


def replay(log, at):
    """(planner, robot (x, y) in odom) after the logged clouds up to sim time at."""
    with open(os.path.join(HERE, '..', 'config', 'navigation.yaml')) as f:
        c = yaml.safe_load(f)['reactive_navigator']
    with open(os.path.join(HERE, '..', '..', 'andabata_description', 'urdf',
                           'andabata.urdf')) as f:
        footprint = footprint_from_urdf(f.read())
    params = RouteParams.from_dict(dict(c['route'], enabled=True))
    pad = c['footprint_padding']
    planner = RoutePlanner(params, half_width(footprint) + pad, circumradius(footprint) + pad)
    builder = PolarMapBuilder(paper_radii(c['tau'], c['num_radii'], c['max_radius']),
                              c['num_sectors'], c['nontraversable_fraction'],
                              c['traversable_fraction'], c['overhang_height'],
                              c['step_height'], max(c['clearance_reach'], params.range))
    maps = sorted((m for m in log.maps if m.map_index == 0), key=lambda m: m.stamp)
    robot = None
    for k, m in enumerate(maps):
        if m.stamp > at:
            break
        robot = m.center
        cloud = log.clouds.get(m.scan_stamp)
        if cloud is None:
            continue
        grid = builder.build(cloud[:, :3], cloud[:, 3].astype(int), (m.center[0], m.center[1],
                                                                      np.nan))
        planner.remember(k, m.stamp, m.stamp, m.center, grid.obstacles)
    return planner, robot


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--world', required=True)
    ap.add_argument('--before', required=True, help='run_mission report folder, route off')
    ap.add_argument('--now', required=True, help='run_mission report folder, route on')
    ap.add_argument('--at', type=float, required=True, help='replay until this sim time [s]')
    ap.add_argument('--out', required=True)
    ap.add_argument('--labels', nargs=2, default=('route off (before)', 'route on (now)'),
                    metavar=('BEFORE', 'NOW'), help='legend of the two runs')
    ap.add_argument('--view', nargs=3, type=float, metavar=('X', 'Y', 'HALF'),
                    help='draw the square of half side HALF round (X, Y) [m, world]')
    args = ap.parse_args()
    world = load_world_view(args.world)
    fig, ax = plt.subplots(figsize=(7.5, 6.0))
    _world_axes(ax, world)
    for folder, label, colour, style in ((args.before, args.labels[0], '#d62728', '--'),
                                         (args.now, args.labels[1], '#1f4fd6', '-')):
        log = MissionLog.load(os.path.join(folder, 'mission_log.npz'))
        t = log.truth
        ax.plot(t[:, 1], t[:, 2], style, color=colour, lw=1.4,
                label='%s: %s' % (label, outcome(folder)))
    start = np.array(log.start[:2])   # odom is world-aligned, its origin at the start
    t0 = log.t_start or 0.0
    planner, robot = replay(log, t0 + args.at)
    goal = np.asarray(log.waypoints)[-1]
    route = planner.plan(robot, goal - start)
    pts = planner.memory.points() + start
    ax.plot(pts[:, 0], pts[:, 1], '.', color='black', ms=1.5, label='remembered obstacle points')
    origin, blocked, _near = planner.grid(robot)
    res = planner.params.resolution
    ext = (origin[0] + start[0] - res / 2, origin[0] + start[0] + (blocked.shape[1] - .5) * res,
           origin[1] + start[1] - res / 2, origin[1] + start[1] + (blocked.shape[0] - .5) * res)
    ax.imshow(np.ma.masked_where(~blocked, blocked), origin='lower', extent=ext, cmap='Greys',
              alpha=0.3, vmin=0, vmax=1.5)
    r = np.array(robot) + start
    if route.path.size:
        p = route.path + start
        ax.plot(p[:, 0], p[:, 1], '-', color='#ff7f0e', lw=2.0, label='route at t = %.0f s'
                % args.at)
    # The carrot's bearing; as long as its reach where the carrot is a visible one (a bend).
    length = route.reach if math.isfinite(route.reach) else planner.params.lookahead
    ax.annotate('', r + length * np.array([math.cos(route.bearing), math.sin(route.bearing)]), r,
                arrowprops=dict(arrowstyle='->', color='#ff7f0e', lw=2))
    if math.isfinite(route.reach):
        ax.plot([], [], '-', color='#ff7f0e', lw=2, label='visible carrot at t = %.0f s: '
                'lines clear for %.2f m' % (args.at, route.reach))
    ax.plot(*r, 'o', color='#1f4fd6', ms=6)
    ax.plot(*goal, 'o', color='green', ms=6)
    ax.add_patch(plt.Circle(goal, log.proximity_radius, fill=False, ec='green', lw=1.2))
    ax.plot(*start, 'x', color='black', ms=9, mew=2)
    lo, hi = np.minimum(start, goal) - 4.0, np.maximum(start, goal) + 4.0
    if args.view:
        lo, hi = np.array(args.view[:2]) - args.view[2], np.array(args.view[:2]) + args.view[2]
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect('equal')
    ax.legend(loc='lower left', fontsize=7, framealpha=0.9)
    ax.set_title('%s: start (x), goal (green circle)%s' % (
        os.path.basename(args.world), ', ' + route.reason if route.reason else ''), fontsize=9)
    fig.tight_layout()
    fig.savefig(args.out, dpi=90)
    print('figure_route: wrote %s' % args.out, file=sys.stderr)


if __name__ == '__main__':
    main()
