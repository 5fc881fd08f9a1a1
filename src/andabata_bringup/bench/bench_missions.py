#!/usr/bin/env python3
"""Benchmark: short missions in seeded generated worlds, the whole stack in closed loop.

    .venv/bin/python3 src/andabata_bringup/bench/bench_missions.py --out FILE [--seeds 10]

For each seed N: `generate_world --seed N` writes a natural world, a one-waypoint mission is
placed `--distance` metres from the world's start in the first free direction, and run_mission
runs it in synchronous mode as fast as the machine allows. Writes one flat JSON object:
missions.success_rate, missions.collisions (total), missions.path_length_ratio (mean travelled /
straight line over successful missions), missions.runs, and sim.rtf_closed_loop (median
real-time factor of the runs: sim seconds per wall second, whole stack).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

from andabata_bringup.metrics import path_length  # noqa: F401  (documents the ratio's source)
from andabata_bringup.world_view import load_world_view, points_in_polygon


def free_goal(world, distance, clearance=2.5):
    """A goal `distance` m from the start, away from hazards and inside the world."""
    x0, y0, yaw = world.start or (0.0, 0.0, 0.0)
    xmin, xmax, ymin, ymax = world.extent
    for k in range(16):
        # Straight ahead first, then alternately left and right of it.
        angle = yaw + (k + 1) // 2 * (math.pi / 8) * (1 if k % 2 else -1)
        goal = np.array([x0 + distance * math.cos(angle), y0 + distance * math.sin(angle)])
        if not (xmin + 3 < goal[0] < xmax - 3 and ymin + 3 < goal[1] < ymax - 3):
            continue
        ok = True
        for o in world.obstacles:
            if o.cls == 'puddle':
                continue
            grown = o.polygon + clearance * (o.polygon - o.polygon.mean(axis=0)) / np.maximum(
                np.linalg.norm(o.polygon - o.polygon.mean(axis=0), axis=1, keepdims=True), 1e-9)
            if points_in_polygon(goal[None], grown)[0]:
                ok = False
                break
        if ok:
            return goal
    return None


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, **kw)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', required=True, help='JSON file to write')
    parser.add_argument('--seeds', type=int, default=10, help='number of worlds (seeds 1..N)')
    parser.add_argument('--distance', type=float, default=20.0, help='goal distance [m]')
    parser.add_argument('--work', default=None, help='folder for worlds and reports')
    parser.add_argument('--reuse', action='store_true',
                        help='redraw the reports already in --work instead of running again')
    args = parser.parse_args(argv)
    work = args.work or tempfile.mkdtemp(prefix='bench_missions_')
    os.makedirs(work, exist_ok=True)
    runs = []
    for seed in range(1, args.seeds + 1):
        world_file = os.path.join(work, 'world_%d.yaml' % seed)
        gen = run(['rosrun', 'andabata_bullet_sim', 'generate_world', '--seed', str(seed),
                   '--out', world_file])
        if gen.returncode != 0 or not os.path.isfile(world_file):
            print('bench_missions: generate_world --seed %d failed:\n%s' % (seed, gen.stdout),
                  file=sys.stderr)
            return 1
        world = load_world_view(world_file)
        goal = free_goal(world, args.distance)
        if goal is None:
            print('bench_missions: seed %d: no free goal, skipped' % seed, file=sys.stderr)
            continue
        mission_file = os.path.join(work, 'mission_%d.yaml' % seed)
        with open(mission_file, 'w') as f:
            f.write('waypoints:\n  - {east: %.2f, north: %.2f}\n' % tuple(goal))
        out = os.path.join(work, 'seed_%d' % seed)
        if args.reuse and os.path.isfile(os.path.join(out, 'mission_log.npz')):
            from andabata_bringup import report
            report.main([out, '--world', world_file])
            res = None
        else:
            res = run(['rosrun', 'andabata_bringup', 'run_mission', '--no-progress', '--world',
                       world_file, '--mission', mission_file, '--seed', str(seed), '--rtf', '0',
                       '--sync', '--keep-going', '--out', out])
        try:
            with open(os.path.join(out, 'metrics.json')) as f:
                m = json.load(f)
        except OSError:
            print('bench_missions: seed %d: no metrics\n%s'
                  % (seed, res.stdout[-2000:] if res else ''), file=sys.stderr)
            continue
        runs.append(m)
        print('bench_missions: seed %d: %s (%s), %.1f m, ratio %.2f, %d collisions, rtf %.1f'
              % (seed, 'reached' if m['success'] else 'FAILED', m['reason'], m['path_length_m'],
                 m['path_length_ratio'] or float('nan'), m['collisions'], m['rtf'] or 0.0),
              file=sys.stderr)
    ok = [m for m in runs if m['success']]
    rtfs = [m['rtf'] for m in runs if m.get('rtf')]
    result = {
        'missions.runs': len(runs),
        'missions.success_rate': len(ok) / len(runs) if runs else 0.0,
        'missions.collisions': int(sum(m['collisions'] for m in runs)),
        'missions.path_length_ratio': float(np.mean([m['path_length_ratio'] for m in ok]))
        if ok else None,
        'sim.rtf_closed_loop': float(np.median(rtfs)) if rtfs else None,
    }
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2, sort_keys=True)
    print(json.dumps(result, indent=2, sort_keys=True))
    return 0


if __name__ == '__main__':
    sys.exit(main())
