"""andabata_evaluate: a grid of missions on Dask, resumable, one table and an HTML summary.

    andabata_evaluate --kind natural --seeds 301-320 --out DIR [--noise-seeds 0,1]
                      [--mission auto|FILE] [--workers N | --scheduler tcp://HOST:8786]
                      [name:=value ...]
    andabata_evaluate --worlds W1.yaml W2.yaml --mission M.yaml --out DIR

Exit status: 0 every run left a report (whatever the missions' outcomes), 1 some runs left none
(failures/ says why), 2 bad input or an unreachable scheduler (nothing run), 130 interrupted
(every finished run is kept; the same command resumes).
"""
import argparse
import os
import sys

from andabata_evaluate import cluster, grid, summary
from andabata_evaluate.runner import is_finished, read_row

EXIT_OK, EXIT_SOME_FAILED, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


def add_grid_arguments(parser):
    parser.add_argument('--kind', default='', help='generated world kinds, comma-separated (%s)'
                        % ', '.join(grid.KINDS))
    parser.add_argument('--seeds', default='', help='world seeds of the kinds: N-M,K,...')
    parser.add_argument('--worlds', nargs='+', default=[], metavar='W.yaml', help='world files')
    parser.add_argument('--mission', default='auto',
                        help="mission file for every world, or 'auto': the world's own goal "
                             "(clutter, forest), else --distance m ahead in the first free "
                             "direction (natural; andabata_bringup.world_view.free_goal)")
    parser.add_argument('--distance', type=float, default=20.0,
                        help="goal distance of 'auto' missions without a world goal [m]")
    parser.add_argument('--noise-seeds', default='0',
                        help='sensor-noise seeds (run_mission --seed)')
    parser.add_argument('--time-limit', type=float, default=None,
                        help='sim-time limit of each run [s] (default: run_mission\'s rule)')
    parser.add_argument('--wall-limit', type=float, default=3600.0,
                        help='wall-time limit of each run [s], a backstop to run_mission\'s own')


def add_cluster_arguments(parser):
    parser.add_argument('--workers', type=int, default=None,
                        help='LocalCluster worker processes (default: one per core)')
    parser.add_argument('--scheduler', default=None,
                        help='address of a running Dask scheduler (tcp://HOST:8786) whose '
                             'workers have this workspace sourced and see --out')
    parser.add_argument('--no-progress', action='store_true', help='no progress bar')


def grid_from_args(args, launch_args=(), launch=''):
    kinds = [k for k in args.kind.split(',') if k]
    return grid.make_grid(kinds=kinds, seeds=grid.parse_seeds(args.seeds) if args.seeds else [],
                          world_files=args.worlds, mission=args.mission,
                          noise_seeds=grid.parse_seeds(args.noise_seeds),
                          launch_args=launch_args, launch=launch)


def run_options(args):
    return dict(wall_limit=args.wall_limit, time_limit=args.time_limit, distance=args.distance)


def run_grid(client, runs, out, args, title):
    """Runs the grid, then writes results.csv and summary.html from every run there is."""
    rows = []
    try:
        rows = cluster.evaluate(client, runs, out, progress=not args.no_progress,
                                **run_options(args))
    finally:
        # Interrupted or not: the table of what finished.
        rows = rows or [read_row(out, r) for r in runs if is_finished(out, r)]
        if rows:
            frame = summary.table(rows)
            summary.write_table(frame, os.path.join(out, 'results.csv'))
            summary.write_summary(frame, out, title)
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(prog='andabata_evaluate',
                                     description=__doc__.splitlines()[0])
    add_grid_arguments(parser)
    add_cluster_arguments(parser)
    parser.add_argument('--out', required=True, help='evaluation folder (resumes if it exists)')
    parser.add_argument('--launch', default='', help=argparse.SUPPRESS)
    parser.add_argument('launch_args', nargs='*', metavar='name:=value',
                        help='extra mission.launch arguments for every run')
    args = parser.parse_args(argv)
    try:
        runs = grid_from_args(args, grid.with_overlay_checked(args.launch_args), args.launch)
    except grid.GridError as err:
        print('andabata_evaluate: %s' % err, file=sys.stderr)
        return EXIT_INPUT
    out = os.path.abspath(args.out)
    try:
        client = cluster.connect(args.scheduler, args.workers)
    except cluster.SchedulerUnreachable as err:
        print('andabata_evaluate: %s' % err, file=sys.stderr)
        return EXIT_INPUT
    os.makedirs(out, exist_ok=True)
    try:
        rows = run_grid(client, runs, out, args, 'andabata_evaluate: %d runs' % len(runs))
    except KeyboardInterrupt:
        print('andabata_evaluate: interrupted; finished runs are kept in %s' % out,
              file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        cluster.close(client)
    numbers = summary.stats(summary.table(rows))
    print('andabata_evaluate: %s; table %s, summary %s'
          % (', '.join('%s %s' % kv for kv in numbers.items()),
             os.path.join(out, 'results.csv'), os.path.join(out, 'summary.html')))
    return EXIT_SOME_FAILED if numbers['evaluation_failures'] else EXIT_OK
