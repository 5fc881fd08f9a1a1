#!/usr/bin/env python3
"""Benchmark (issue 15): the fault schedules of test/faults, each on its mission, on a test seed.

    make faults            # ~5-10 min per fault on this shared machine, so not in make bench;
                           # results/bench/reliability.json is merged by the next make bench
    .venv/bin/python3 src/andabata_bringup/bench/faults.py --out FILE [--seed 399] [--only S...]

Each schedule runs once with run_mission (synchronous, as fast as the machine allows) in the
rock world with the same mission as its rostest, but on test seed --seed (399: sensor noise
nothing was tuned on nor looked at, away from the mission bench's seeds, which count up from
its --first-seed; the rostests use seed 1). A fault is survived when the mission ends as its
rostest expects (reached, or failed with the expected reason) with no contact. Writes reliability.faults_total, reliability.faults_survived and
reliability.seed.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import rospkg

# schedule (test/faults) -> mission (test/missions) and the reason it must end with (None:
# reached), as in its fault_*.test
FAULTS = (('sensor_dropouts.yaml', 'straight_10m.yaml', None),
          ('gps_lies.yaml', 'straight_10m.yaml', None),
          ('gps_lost.yaml', 'straight_10m.yaml', 'no_gps'),
          ('compass_jump.yaml', 'straight_10m.yaml', None),
          ('cmd_vel_flood.yaml', 'straight_10m.yaml', None),
          ('sensor_fuzz.yaml', 'straight_10m.yaml', None),
          ('node_kills.yaml', 'straight_25m.yaml', None))


def run_fault(test, schedule, mission, seed, out):
    subprocess.run(['rosrun', 'andabata_bringup', 'run_mission', '--no-progress', '--world',
                    os.path.join(test, 'worlds', 'rock.yaml'), '--mission',
                    os.path.join(test, 'missions', mission), '--seed', str(seed), '--rtf', '0',
                    '--sync', '--time-limit', '400', '--out', out,
                    'faults:=%s' % os.path.join(test, 'faults', schedule)],
                   stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    try:
        with open(os.path.join(out, 'metrics.json')) as f:
            return json.load(f)
    except OSError:
        return {'success': False, 'reason': 'no metrics.json', 'collisions': 0}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--out', required=True)
    parser.add_argument('--seed', type=int, default=399)
    parser.add_argument('--only', nargs='+', metavar='SCHEDULE',
                        help='these schedules of the table alone (e.g. gps_lies.yaml)')
    args = parser.parse_args(argv)
    faults = [f for f in FAULTS if not args.only or f[0] in args.only]
    test = os.path.join(rospkg.RosPack().get_path('andabata_bringup'), 'test')
    work = tempfile.mkdtemp(prefix='andabata_faults_')
    survived = 0
    for schedule, mission, reason in faults:
        m = run_fault(test, schedule, mission, args.seed,
                      os.path.join(work, schedule.split('.')[0]))
        ended = bool(m['success']) if reason is None else \
            not m['success'] and reason in m['reason']
        ok = ended and m['collisions'] == 0
        survived += ok
        print('faults: %s: %s (%s)' % (schedule, 'survived' if ok else 'FAILED', m['reason']),
              file=sys.stderr)
    result = {'reliability.faults_total': len(faults),
              'reliability.faults_survived': survived,
              'reliability.seed': args.seed}
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2, sort_keys=True)
    print(json.dumps(result, indent=2, sort_keys=True))


if __name__ == '__main__':
    main()
