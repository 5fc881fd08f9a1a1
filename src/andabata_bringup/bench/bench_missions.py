#!/usr/bin/env python3
"""Benchmark: missions in generated worlds of TEST seeds, the whole stack in closed loop.

    .venv/bin/python3 src/andabata_bringup/bench/bench_missions.py --out FILE [--missions 20]
    BENCH_MISSIONS=N make bench          # N missions of each kind (default 20)

Seeds (README "Seeds"): navigation was tuned on seeds 1-99, perception trains and validates on
100-249; this bench uses only test seeds from --first-seed (301) on, which nothing was tuned on
(seed 300 was looked at while tuning: README; a later bench starts past the seeds an earlier
one has shown). For each kind (natural, clutter) it takes seeds --first-seed, --first-seed + 1,
... until --missions worlds were generated (a
clutter seed the generator refuses as impassable, exit 2, is skipped and counted). Natural: a
one-waypoint mission `--distance` metres from the world's start in the first free direction;
clutter: the world's own goal, 10-20 m away through its corridor. run_mission runs each in
synchronous mode as fast as the machine allows. Writes one flat JSON object:
missions.success_rate (natural), missions.clutter_success_rate, missions.collisions (total of
both), missions.clutter_collisions, missions.path_length_ratio (mean travelled / straight line
over successful natural missions), missions.runs, missions.clutter_runs,
missions.clutter_refused, missions.first_seed / missions.clutter_first_seed (the first test
seed of each kind), missions.scenarios_passed / missions.scenarios_total (the paper's
failures as test worlds: canopy, low bough, goal behind tall grass, puddle; reached without
contact; puddle_mission.test also checks that the robot kept off the water),
and sim.rtf_closed_loop (median real-time factor of all runs).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

from andabata_bringup.metrics import path_length  # noqa: F401  (documents the ratio's source)
from andabata_bringup.world_view import load_world_view, mission_goal


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, **kw)


FIRST_TEST_SEED = 301   # test seeds: 301-999, never used for tuning or training (300 was seen)
LAST_TEST_SEED = 999


def run_kind(kind, count, args, work):
    """Runs `count` missions of one kind; returns (metrics list, refused seeds)."""
    runs, refused = [], []
    seed = args.first_seed
    while len(runs) < count and seed <= LAST_TEST_SEED:
        world_file = os.path.join(work, '%s_%d.yaml' % (kind, seed))
        gen = run(['rosrun', 'andabata_bullet_sim', 'generate_world', '--kind', kind, '--seed',
                   str(seed), '--out', world_file])
        if gen.returncode == 2:
            refused.append(seed)
            seed += 1
            continue
        if gen.returncode != 0 or not os.path.isfile(world_file):
            raise RuntimeError('generate_world --kind %s --seed %d failed:\n%s'
                               % (kind, seed, gen.stdout))
        goal = mission_goal(load_world_view(world_file), args.distance)
        if goal is None:
            print('bench_missions: %s seed %d: no free goal, skipped' % (kind, seed),
                  file=sys.stderr)
            seed += 1
            continue
        mission_file = os.path.join(work, 'mission_%s_%d.yaml' % (kind, seed))
        with open(mission_file, 'w') as f:
            f.write('waypoints:\n  - {east: %.2f, north: %.2f}\n' % tuple(goal))
        out = os.path.join(work, '%s_seed_%d' % (kind, seed))
        if args.reuse and os.path.isfile(os.path.join(out, 'mission_log.npz')):
            from andabata_bringup import report
            report.main([out, '--world', world_file])
            res = None
        else:
            res = run(['rosrun', 'andabata_bringup', 'run_mission', '--no-progress', '--world',
                       world_file, '--mission', mission_file, '--seed', str(seed), '--rtf', '0',
                       '--sync', '--keep-going', '--out', out])
        seed += 1
        try:
            with open(os.path.join(out, 'metrics.json')) as f:
                m = json.load(f)
        except OSError:
            # A run without metrics counts as a failure, not as a skipped world.
            print('bench_missions: %s seed %d: no metrics\n%s'
                  % (kind, seed - 1, res.stdout[-2000:] if res else ''), file=sys.stderr)
            m = {'success': False, 'reason': 'no metrics', 'collisions': 0,
                 'path_length_m': 0.0, 'path_length_ratio': None, 'rtf': None}
        m['seed'] = seed - 1
        runs.append(m)
        print('bench_missions: %s seed %d: %s (%s), %.1f m, ratio %.2f, %d collisions, rtf %.1f'
              % (kind, seed - 1, 'reached' if m['success'] else 'FAILED', m['reason'],
                 m['path_length_m'], m['path_length_ratio'] or float('nan'), m['collisions'],
                 m['rtf'] or 0.0), file=sys.stderr)
    return runs, refused


# The paper's failures as test worlds (test/*_mission.test): world, mission; each passes when
# the goal is reached without contact.
SCENARIOS = (('overhang.yaml', 'straight_25m.yaml'), ('bough.yaml', 'straight_25m.yaml'),
             ('tall_grass.yaml', 'behind_grass.yaml'), ('puddle.yaml', 'straight_25m.yaml'))


def run_scenarios(work):
    """(passed, total) of the scenario missions."""
    import rospkg
    test = os.path.join(rospkg.RosPack().get_path('andabata_bringup'), 'test')
    passed = 0
    for world, mission in SCENARIOS:
        out = os.path.join(work, 'scenario_' + world.split('.')[0])
        run(['rosrun', 'andabata_bringup', 'run_mission', '--no-progress', '--world',
             os.path.join(test, 'worlds', world), '--mission',
             os.path.join(test, 'missions', mission), '--rtf', '0', '--sync', '--out', out])
        try:
            with open(os.path.join(out, 'metrics.json')) as f:
                m = json.load(f)
        except OSError:
            m = {'success': False, 'reason': 'no metrics', 'collisions': 0}
        ok = m['success'] and m['collisions'] == 0
        passed += ok
        print('bench_missions: scenario %s: %s (%s)' % (world, 'passed' if ok else 'FAILED',
                                                       m['reason']), file=sys.stderr)
    return passed, len(SCENARIOS)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', required=True, help='JSON file to write')
    parser.add_argument('--missions', type=int,
                        default=int(os.environ.get('BENCH_MISSIONS', '20')),
                        help='missions of each kind (default: $BENCH_MISSIONS or 20)')
    parser.add_argument('--kinds', default='natural,clutter', help='comma-separated kinds')
    parser.add_argument('--first-seed', type=int, default=FIRST_TEST_SEED,
                        help='first test seed of each kind (default %d; %d-%d are '
                        'test seeds)' % (FIRST_TEST_SEED, FIRST_TEST_SEED, LAST_TEST_SEED))
    parser.add_argument('--distance', type=float, default=20.0,
                        help='goal distance in natural worlds [m]')
    parser.add_argument('--work', default=None, help='folder for worlds and reports')
    parser.add_argument('--no-scenarios', action='store_true',
                        help='leave out the scenario worlds of test/worlds')
    parser.add_argument('--reuse', action='store_true',
                        help='redraw the reports already in --work instead of running again')
    args = parser.parse_args(argv)
    if not FIRST_TEST_SEED <= args.first_seed <= LAST_TEST_SEED:
        parser.error('--first-seed must be a test seed, %d-%d, got %d'
                     % (FIRST_TEST_SEED, LAST_TEST_SEED, args.first_seed))
    work = args.work or tempfile.mkdtemp(prefix='bench_missions_')
    os.makedirs(work, exist_ok=True)
    result, rtfs = {}, []
    for kind in args.kinds.split(','):
        runs, refused = run_kind(kind, args.missions, args, work)
        ok = [m for m in runs if m['success']]
        rtfs += [m['rtf'] for m in runs if m.get('rtf')]
        prefix = 'missions.' if kind == 'natural' else 'missions.%s_' % kind
        result[prefix + 'runs'] = len(runs)
        result[prefix + 'success_rate'] = len(ok) / len(runs) if runs else 0.0
        result[prefix + 'collisions'] = int(sum(m['collisions'] for m in runs))
        if kind == 'natural':
            result['missions.path_length_ratio'] = (
                float(np.mean([m['path_length_ratio'] for m in ok])) if ok else None)
        else:
            result[prefix + 'refused'] = len(refused)
        result[prefix + 'first_seed'] = args.first_seed
        print('bench_missions: %s: %d/%d reached; failed seeds: %s; refused: %s'
              % (kind, len(ok), len(runs), ' '.join(str(m['seed']) for m in runs
                                                   if not m['success']) or 'none',
                 ' '.join(map(str, refused)) or 'none'), file=sys.stderr)
    if 'missions.clutter_collisions' in result and 'missions.collisions' in result:
        result['missions.natural_collisions'] = result['missions.collisions']
        result['missions.collisions'] += result['missions.clutter_collisions']
    if not args.no_scenarios:
        result['missions.scenarios_passed'], result['missions.scenarios_total'] = \
            run_scenarios(work)
    result['sim.rtf_closed_loop'] = float(np.median(rtfs)) if rtfs else None
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2, sort_keys=True)
    print(json.dumps(result, indent=2, sort_keys=True))
    return 0


if __name__ == '__main__':
    sys.exit(main())
