"""andabata_tune: an Optuna study of navigation parameters on tuning seeds, then a test.

    andabata_tune --out DIR --trials 8 --kind natural --seeds 1-3 --test-seeds 301-303
                  [--space FILE] [--only reactive_navigator/k1,steering_node/g] [...]

Each trial's parameters become a YAML overlay (DIR/overlays/KEY.yaml) that mission.launch's
nav_overlay loads over navigation.yaml; the runs of a trial are andabata_evaluate's (DIR/tuning/). Trial 0
is navigation.yaml's own values (the baseline). The study lives in DIR/study.db (SQLite): the
same command resumes it. Then the best parameters and the baseline run once on the test seeds
(DIR/test/) and DIR/best_overlay.yaml and DIR/result.json are written.
Exit status: 0 done, 2 bad input (nothing run), 130 interrupted (resumable).
"""
import argparse
import json
import os
import sys

import yaml

from andabata_evaluate import cluster, evaluate, grid, summary, tuning

EXIT_OK, EXIT_INPUT, EXIT_INTERRUPTED = 0, 2, 130


def package_file(package, *parts):
    import rospkg
    return os.path.join(rospkg.RosPack().get_path(package), *parts)


def write_overlay(out, params, comment):
    path = os.path.join(out, 'overlays', tuning.params_key(params) + '.yaml')
    if not os.path.isfile(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'w') as f:
            f.write(tuning.overlay_yaml(params, comment))
    return path


def runs_for(args, kind, seeds, overlay, launch):
    ns = argparse.Namespace(kind=kind, seeds=seeds, worlds=[], mission=args.mission,
                            noise_seeds=args.noise_seeds)
    return evaluate.grid_from_args(ns, tuple(args.launch_args) + ('nav_overlay:=%s' % overlay,),
                                   launch)


def parse_args(argv):
    parser = argparse.ArgumentParser(prog='andabata_tune', description=__doc__.splitlines()[0])
    evaluate.add_grid_arguments(parser)
    evaluate.add_cluster_arguments(parser)
    parser.set_defaults(kind='natural', seeds='1-3', distance=15.0)
    parser.add_argument('--out', required=True, help='study folder (resumes if it exists)')
    parser.add_argument('--trials', type=int, default=8, help='trials in the study, in all')
    parser.add_argument('--test-kind', default=None, help='world kinds of the test (default '
                        '--kind)')
    parser.add_argument('--test-seeds', default='301-303', help='test world seeds')
    parser.add_argument('--space', default=None, help='search space YAML (default '
                        'config/search_space.yaml)')
    parser.add_argument('--only', default='', help='tune only these names of the space')
    parser.add_argument('--navigation-config', default=None,
                        help='navigation.yaml the names are checked against and the baseline '
                             'is read from (default: andabata_navigation\'s)')
    parser.add_argument('--config', default=None, help='score and seed rules (default '
                        'config/tune.yaml)')
    parser.add_argument('--sampler-seed', type=int, default=0, help='TPE sampler seed')
    parser.add_argument('launch_args', nargs='*', metavar='name:=value',
                        help='extra mission.launch arguments for every run')
    return parser.parse_args(argv)


def check_inputs(args):
    """Everything that can be refused, before a worker starts: (space, baseline, config)."""
    space_file = args.space or package_file('andabata_evaluate', 'config', 'search_space.yaml')
    nav_file = args.navigation_config or package_file('andabata_navigation', 'config',
                                                      'navigation.yaml')
    with open(args.config or package_file('andabata_evaluate', 'config', 'tune.yaml')) as f:
        config = yaml.safe_load(f)
    with open(nav_file) as f:
        nav = yaml.safe_load(f)
    space = tuning.select(tuning.check_space(tuning.load_space(space_file), nav,
                                             os.path.basename(nav_file)), args.only)
    if args.trials < 1:
        raise tuning.SpaceError('--trials must be >= 1, got %d' % args.trials)
    if args.worlds:
        raise tuning.SpaceError('the study runs on generated worlds of named seeds only '
                                '(--kind, --seeds), not on --worlds')
    tuning.check_seeds(grid.parse_seeds(args.seeds), config['tuning_seeds'], 'tuning')
    tuning.check_seeds(grid.parse_seeds(args.test_seeds), config['test_seeds'], 'test')
    for a in args.launch_args:
        if a.startswith('nav_overlay:='):
            raise tuning.SpaceError('nav_overlay:= is set by andabata_tune')
    return space, tuning.defaults(space, nav), config


def main(argv=None):
    args = parse_args(argv)
    args.test_kind = args.test_kind or args.kind
    out = os.path.abspath(args.out)
    try:
        space, baseline, config = check_inputs(args)
        launch = ''   # run_mission's own mission.launch, which takes nav_overlay
        # Builds both grids once (with a placeholder overlay) so that a bad kind, mission or
        # launch argument stops here.
        runs_for(args, args.kind, args.seeds, 'CHECK', launch)
        runs_for(args, args.test_kind, args.test_seeds, 'CHECK', launch)
    except (tuning.SpaceError, grid.GridError) as err:
        print('andabata_tune: %s' % err, file=sys.stderr)
        return EXIT_INPUT
    try:
        client = cluster.connect(args.scheduler, args.workers)
    except cluster.SchedulerUnreachable as err:
        print('andabata_tune: %s' % err, file=sys.stderr)
        return EXIT_INPUT
    os.makedirs(out, exist_ok=True)
    try:
        result = study(client, args, out, space, baseline, config, launch)
    except KeyboardInterrupt:
        print('andabata_tune: interrupted; the study and finished runs are kept in %s' % out,
              file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        cluster.close(client)
    print(json.dumps(result, indent=2, sort_keys=True))
    return EXIT_OK


def evaluate_params(client, args, out, params, kind, seeds, folder, launch, title):
    overlay = write_overlay(out, params, 'andabata_tune trial parameters')
    runs = runs_for(args, kind, seeds, overlay, launch)
    return evaluate.run_grid(client, runs, os.path.join(out, folder), args, title)


def study(client, args, out, space, baseline, config, launch):
    import optuna
    from optuna.trial import TrialState
    study = optuna.create_study(
        study_name='andabata_tune', storage='sqlite:///%s' % os.path.join(out, 'study.db'),
        load_if_exists=True, direction='maximize',
        sampler=optuna.samplers.TPESampler(seed=args.sampler_seed))
    for t in study.trials:
        if t.state == TrialState.RUNNING:   # left by an interrupted session
            study.tell(t.number, state=TrialState.FAIL)
    if not study.trials:
        study.enqueue_trial(baseline)

    def objective(trial):
        params = {name: trial.suggest_float(name, low, high)
                  for name, (low, high) in space.items()}
        rows = evaluate_params(client, args, out, params, args.kind, args.seeds, 'tuning',
                               launch, 'andabata_tune trial %d' % trial.number)
        value, details = tuning.score(rows, config['ratio_weight'])
        for k, v in details.items():
            trial.set_user_attr(k, v)
        return value

    done = sum(t.state == TrialState.COMPLETE for t in study.trials)
    if done < args.trials:
        study.optimize(objective, n_trials=args.trials - done)
    best = study.best_trial
    best_params = {name: best.params[name] for name in space}
    with open(os.path.join(out, 'best_overlay.yaml'), 'w') as f:
        f.write(tuning.overlay_yaml(best_params, (
            'andabata_tune: best of %d trials (trial %d, score %.3f on %s seeds %s)\n'
            'roslaunch andabata_bringup mission.launch (or robot.launch) nav_overlay:=THIS_FILE')
            % (len(study.trials), best.number, best.value, args.kind, args.seeds)))
    result = {'trials': len(study.trials), 'best_trial': best.number, 'best_score': best.value,
              'best_params': best_params, 'baseline_params': baseline,
              'tuning': {'kind': args.kind, 'seeds': args.seeds},
              'test': {'kind': args.test_kind, 'seeds': args.test_seeds}}
    tested = {}
    for name, params in (('baseline', baseline), ('best', best_params)):
        key = tuning.params_key(params)
        if key not in tested:   # the best may be the baseline: its test runs once
            tested[key] = evaluate_params(client, args, out, params, args.test_kind,
                                          args.test_seeds, os.path.join('test', name), launch,
                                          'andabata_tune test: %s' % name)
        rows = tested[key]
        value, details = tuning.score(rows, config['ratio_weight'])
        numbers = summary.stats(summary.table(rows))
        result['test'][name] = dict(details, score=value, **{
            k: numbers[k] for k in ('success_rate', 'path_length_ratio_median',
                                    'min_clearance_m_median')})
    with open(os.path.join(out, 'result.json'), 'w') as f:
        json.dump(result, f, indent=2, sort_keys=True)
    return result
