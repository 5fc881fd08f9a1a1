#!/usr/bin/env python3
"""Scaling of andabata_evaluate: the same missions on 1 and then on 2 LocalCluster workers.

    .venv/bin/python3 src/andabata_evaluate/bench/scale.py --out FILE [--missions 4]
    make bench-scale          # writes results/bench/eval_scale.json (merged by make bench)

Not in `make bench` (named scale.py, not bench_*.py): 2 x N missions take ~10-20 min here.
Missions: natural worlds of test seeds 301.. (a goal --distance m ahead), synchronous,
unpaced. Writes eval.missions_per_hour_1worker, eval.missions_per_hour_2workers, their ratio
eval.scaling_2workers, eval.scale_missions, and the 1-minute load average and core count
seen before each pass (eval.scale_load_1worker, eval.scale_load_2workers, eval.scale_cores):
on a shared machine the ratio depends on the other load.
"""
import argparse
import json
import os
import sys
import tempfile
import time

from andabata_evaluate import cluster, grid


def one_pass(runs, out, workers, options):
    client = cluster.connect(workers=workers)
    try:
        load = os.getloadavg()[0]
        start = time.time()
        rows = cluster.evaluate(client, runs, out, progress=False, **options)
        wall = time.time() - start
    finally:
        cluster.close(client)
    return rows, wall, load


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', required=True, help='JSON file to write')
    parser.add_argument('--missions', type=int, default=4, help='missions in each pass')
    parser.add_argument('--distance', type=float, default=15.0, help='goal distance [m]')
    parser.add_argument('--work', default=None, help='folder for the two passes')
    args = parser.parse_args(argv)
    work = args.work or tempfile.mkdtemp(prefix='bench_scale_')
    runs = grid.make_grid(kinds=['natural'], seeds=range(301, 301 + args.missions))
    options = dict(distance=args.distance, wall_limit=1800.0)
    result = {'eval.scale_missions': len(runs), 'eval.scale_cores': cluster.default_workers()}
    for workers, name in ((1, '1worker'), (2, '2workers')):
        rows, wall, load = one_pass(runs, os.path.join(work, name), workers, options)
        result['eval.missions_per_hour_%s' % name] = len(rows) * 3600.0 / wall
        result['eval.scale_load_%s' % name] = load
        print('bench scale: %d worker(s): %d missions in %.0f s, %d reached, load %.1f'
              % (workers, len(rows), wall, sum(bool(r.get('success')) for r in rows), load),
              file=sys.stderr)
    result['eval.scaling_2workers'] = (result['eval.missions_per_hour_2workers']
                                       / result['eval.missions_per_hour_1worker'])
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(result, f, indent=2, sort_keys=True)
    print(json.dumps(result, indent=2, sort_keys=True))
    return 0


if __name__ == '__main__':
    sys.exit(main())
