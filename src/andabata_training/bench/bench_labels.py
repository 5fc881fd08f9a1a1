#!/usr/bin/env python3
"""Benchmark: the classifier's labels on the clouds the running stack makes, in test worlds.

    .venv/bin/python3 src/andabata_training/bench/bench_labels.py --out FILE
        [--seeds 306-311] [--clouds 20] [--work DIR] [--reuse] [--record DIR] [--launch-arg name:=value ...]

For each test seed N (never used for training or validation: models/metrics.json):
`generate_world --seed N`, a one-waypoint mission 30 m away in a free direction (as
bench_missions), then run_mission (synchronous, sensor noise seed N, as fast as the machine
allows) with andabata_training's label_bench.launch: mission.launch with publish_labels:=true
plus label_recorder, which compares points/classified with the true label carried through
points/features, per band of horizontal distance from the robot, for `--clouds` 3D scans after
the first. Writes one flat JSON object:
  perception.runtime_false_red    worst band within 8 m of ground labelled nontraversable (goal <= 0.02)
  perception.runtime_missed_near  obstacle points within 4 m labelled traversable (goal <= 0.05)
  perception.runtime_false_red_<lo>_<hi>m, perception.runtime_missed_<lo>_<hi>m  every band
  perception.runtime_clouds       3D scans compared in all
and prints the per-band table (the perception README's form). --record DIR also writes the
compared clouds of seed N to DIR/seed_N.npz (train_model.py's recording format, every candidate
feature): closed-loop clouds for choices on the validation seeds (train_model.py --closed-loop).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import rospkg

from andabata_perception.label_rates import LabelTally


def seed_list(text):
    out = []
    for part in text.split(','):
        a, _, b = part.partition('-')
        out.extend(range(int(a), int(b or a) + 1))
    return out


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, **kw)


def executable(package, name):
    import roslib.packages
    found = roslib.packages.find_node(package, name)
    if not found:
        sys.exit('bench_labels: %s of package %s not found (make build)' % (name, package))
    return found[0]


def record_world(seed, work, clouds, reuse, launch_args, record=None):
    """Runs the stack in the world of `seed`; returns its LabelTally (None: nothing recorded)."""
    bringup = rospkg.RosPack().get_path('andabata_bringup')
    sys.path.insert(0, os.path.join(bringup, 'bench'))
    from bench_missions import free_goal  # one goal rule for both closed-loop benchmarks
    from andabata_bringup.world_view import load_world_view
    labels = os.path.join(work, 'labels_%d.json' % seed)
    if reuse and os.path.isfile(labels):
        return LabelTally.load(labels)
    world_file = os.path.join(work, 'world_%d.yaml' % seed)
    gen = run([executable('andabata_bullet_sim', 'generate_world'), '--seed', str(seed),
               '--out', world_file])
    if gen.returncode != 0:
        print('bench_labels: seed %d skipped: generate_world failed:\n%s' % (seed, gen.stdout),
              file=sys.stderr)
        return None
    goal = free_goal(load_world_view(world_file), 30.0)
    if goal is None:
        print('bench_labels: seed %d: no free goal, skipped' % seed, file=sys.stderr)
        return None
    mission_file = os.path.join(work, 'mission_%d.yaml' % seed)
    with open(mission_file, 'w') as f:
        f.write('waypoints:\n  - {east: %.2f, north: %.2f}\n' % tuple(goal))
    if os.path.exists(labels):
        os.remove(labels)
    if record:
        os.makedirs(record, exist_ok=True)
        launch_args = list(launch_args) + ['recording:=%s' % os.path.join(record, 'seed_%d.npz' % seed)]
    res = run([executable('andabata_bringup', 'run_mission'), '--no-progress', '--world', world_file,
               '--mission', mission_file, '--seed', str(seed), '--rtf', '0', '--sync',
               '--keep-going', '--out', os.path.join(work, 'seed_%d' % seed),
               '--launch', os.path.join(rospkg.RosPack().get_path('andabata_training'), 'launch',
                                        'label_bench.launch'),
               'output:=%s' % labels, 'clouds:=%d' % clouds] + list(launch_args))
    if not os.path.isfile(labels):
        print('bench_labels: seed %d: no labels recorded\n%s' % (seed, res.stdout[-3000:]),
              file=sys.stderr)
        return None
    return LabelTally.load(labels)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', required=True, help='JSON file to write')
    parser.add_argument('--seeds', default='306-311',
                        help='test seeds (perception README: 306-311 judge the committed model)')
    parser.add_argument('--clouds', type=int, default=20, help='3D scans compared per world')
    parser.add_argument('--work', default=None, help='folder for worlds, reports and counts')
    parser.add_argument('--reuse', action='store_true', help='reuse the counts already in --work')
    parser.add_argument('--record', default=None,
                        help='folder: also record the compared clouds of each seed (seed_N.npz)')
    parser.add_argument('--launch-arg', action='append', default=[],
                        help='extra name:=value for label_bench.launch')
    args = parser.parse_args(argv)
    work = os.path.abspath(args.work or tempfile.mkdtemp(prefix='bench_labels_'))
    os.makedirs(work, exist_ok=True)
    total = LabelTally()
    for seed in seed_list(args.seeds):
        t = record_world(seed, work, args.clouds, args.reuse, args.launch_arg,
                         args.record and os.path.abspath(args.record))
        if t is None:
            continue
        print('bench_labels: seed %d: %d clouds, false red %s, missed 0-4 m %s'
              % (seed, t.clouds, t.false_red(), t.missed()), file=sys.stderr)
        total.add_tally(t)
    if not total.clouds:
        print('bench_labels: nothing recorded', file=sys.stderr)
        return 1
    result = {'perception.runtime_false_red': total.false_red(8.0),
              'perception.runtime_missed_near': total.missed(4.0),
              'perception.runtime_clouds': total.clouds}
    for lo, hi, _, fr, _, missed in total.rows():
        result['perception.runtime_false_red_%g_%gm' % (lo, hi)] = fr
        result['perception.runtime_missed_%g_%gm' % (lo, hi)] = missed
    total.save(os.path.join(work, 'labels_all.json'))
    print(total.table())
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2, sort_keys=True)
    print(json.dumps(result, indent=2, sort_keys=True))
    return 0


if __name__ == '__main__':
    sys.exit(main())
