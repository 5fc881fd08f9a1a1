#!/usr/bin/env python3
"""Reproducible training of the traversability forest (what `make model` runs).

  train_model.py collect  run the simulator with labels in seeded generated worlds, drive the
                          robot, record the clouds of the C++ nodes levelled by navigation's
                          odometry_node, as at runtime (one npz per seed)
  train_model.py evaluate feature ablation and forest sizing: fitted on the training seeds,
                          scored on the validation seeds; the model, its numbers on the test
                          seeds (models/metrics.json), the tables, the figure and the compact
                          committed training data
  train_model.py fit      refit the model from the committed training data only (seconds)
  train_model.py all      collect, then evaluate
  train_model.py tables   print the README's tables from models/*.json
  train_model.py runtime  bench_labels.py (the whole stack in the test worlds): the per-band
                          runtime rates into models/metrics.json
  train_model.py diagnose the same drive levelled by the raw IMU attitude, the filtered odometry
                          and the ground-truth pose: how much of the error the pose makes

Seeds: training 100-119, validation 200-212, test 300-302, runtime test 306-311 (TRAIN_SEEDS
below). Recordings go to results/training/; `evaluate --closed-loop DIR` also reads the closed
loop's recordings of `bench_labels.py --record DIR`."""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

from andabata_perception import training
from andabata_perception.traversability_forest import TraversabilityForest, load_training_data

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # andabata_training
WS = os.path.dirname(os.path.dirname(HERE))
# The model and its data: andabata_perception's source tree, which this tool rewrites.
PKG = os.path.join(os.path.dirname(HERE), 'andabata_perception')
CANDIDATES = ['scatterness', 'linearness', 'surfaceness', 'normal_verticality', 'line_verticality',
              'height_range', 'height_above_min', 'relative_height', 'height_above_sensor',
              'context_height_above_min', 'context_height_range']
# Chosen by the ablation and sizing tables (README); `evaluate` prints them anew.
FOREST_PARAMS = {'n_estimators': 5, 'max_depth': 14, 'min_samples_leaf': 5, 'random_state': 0}
FOREST_N_JOBS = 1  # prediction threads, as config/perception.yaml (threads cost more than they save)
# Seed roles (models/metrics.json repeats them). 1-99 are navigation's tuning seeds (1-10 the
# missions bench, 1 the demo world); the rostest worlds are hand-written files.
TRAIN_SEEDS = '100-119'       # fit the forests
VALIDATION_SEEDS = '200-212'  # feature choice, forest size, nontraversable threshold (208: no free goal)
TEST_SEEDS = '300-302'        # reported numbers only (offline accuracy)
# The runtime bench's worlds (bench_labels.py's default): 300-302 judged the first round of
# issue 12 and so shaped the second; 303-305 judged the second's candidate and the first round's
# model; 306-311 the third round (the committed model and the previous one, once, side by side).
RUNTIME_SEEDS = '306-311'
COMMITTED_POINTS = 150000  # training points kept in data/training_data.npz (~1.9 MB with 4 features)
THRESHOLDS = (0.8, 0.75, 0.7, 0.65, 0.6, 0.55, 0.5, 0.45, 0.4, 0.35, 0.3, 0.25, 0.2)  # nontraversable vote shares
MAX_FALSE_RED = 0.02  # worst band within 8 m on the validation seeds: the runtime goal
MAX_MISSED = 0.05  # obstacle points within 4 m labelled traversable: the other runtime goal
# A feature is added only if it cuts the missed share within 4 m on the validation seeds by this
# much: the runtime bench's missed share moves by about +-0.01 between runs (README).
MIN_MISSED_GAIN = 0.01


def seeds(text):
    out = []
    for part in text.split(','):
        if '-' in part:
            a, b = part.split('-')
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def executable(package, name):
    """Path of a package's node or script, as rosrun would find it (Debian has no rosrun)."""
    import roslib.packages
    found = roslib.packages.find_node(package, name) or roslib.packages.find_node(package, name + '.py')
    if not found:
        sys.exit('collect: %s of package %s not found; build the workspace (make build)' % (name, package))
    return found[0]


def world_file(args, seed):
    """The generated world of seed, or None (and why) when generate_world fails for it."""
    world = os.path.join(args.recordings, 'world_%d.yaml' % seed)
    if not os.path.exists(world):
        gen = subprocess.run([executable('andabata_bullet_sim', 'generate_world'), '--seed', str(seed),
                              '--out', world], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             universal_newlines=True)
        if gen.returncode != 0:
            print('%s: seed %d skipped: generate_world failed: %s'
                  % (args.command, seed, gen.stdout.strip().splitlines()[-1:]), flush=True)
            return None
    return os.path.abspath(world)


def record(args, seed, name, launch_args):
    """One run of andabata_training's record_labelled.launch in the world of seed, on a master
    of its own; its log is results/training/<name>.log."""
    world = world_file(args, seed)
    if world is None:
        return 0.0
    port = 11400 + seed % 500
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost')
    cmd = ['roslaunch', '--port', str(port), 'andabata_training', 'record_labelled.launch',
           'world:=%s' % world, 'seed:=%d' % seed] + launch_args
    print('%s: seed %d: %s' % (args.command, seed, ' '.join(cmd)), flush=True)
    t0 = time.time()
    with open(os.path.join(args.recordings, name + '.log'), 'w') as log:
        try:
            subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, timeout=args.timeout)
        except subprocess.TimeoutExpired:
            print('%s: seed %d timed out after %d s' % (args.command, seed, args.timeout))
    return time.time() - t0


def collect(args):
    """Records every seed's clouds through the runtime's own nodes: navigation's odometry_node
    (encoders + IMU, sensor noise on) levels the scans, never the ground-truth pose."""
    os.makedirs(args.recordings, exist_ok=True)
    for seed in seeds(args.train_seeds) + seeds(args.validation_seeds) + seeds(args.test_seeds):
        out = os.path.join(args.recordings, 'seed_%d.npz' % seed)
        if os.path.exists(out) and not args.force:
            print('collect: %s exists, kept (--force to redo)' % out)
            continue
        dt = record(args, seed, 'seed_%d' % seed, ['pose:=odometry', 'output:=%s' % os.path.abspath(out),
                                                    'clouds:=%d' % args.clouds])
        print('collect: seed %d done in %.0f s: %s' % (seed, dt, 'ok' if os.path.exists(out) else 'NO RECORDING'),
              flush=True)


def load(args, which, wandering=True, closed_loop=True):
    """{seed: recording} of the seeds in `which`: the wandering driver's (--recordings) and/or
    the closed loop's (--closed-loop) clouds of each seed, joined."""
    folders = ([args.recordings] if wandering else []) + ([args.closed_loop] if closed_loop and args.closed_loop
                                                          else [])
    recs = {}
    for seed in seeds(which):
        paths = [os.path.join(f, 'seed_%d.npz' % seed) for f in folders]
        found = [training.load_recording(p) for p in paths if os.path.exists(p)]
        if found:
            recs[seed] = training.concat_recordings(found)
        else:
            print('evaluate: no recording for seed %d (%s)' % (seed, ', '.join(paths)))
    return recs


def evaluate(args):
    """Choices on the validation seeds, the model from the training seeds, numbers on the test
    seeds (evaluated once, at the end: nothing is chosen from them)."""
    # With --closed-loop the choices are made on the validation worlds' closed-loop clouds only
    # (what the runtime goals measure); the offline test accuracy stays on the wandering clouds.
    train, val, test = (load(args, args.train_seeds),
                        load(args, args.validation_seeds, wandering=not args.closed_loop),
                        load(args, args.test_seeds, closed_loop=False))
    if not train or not val or not test:
        sys.exit('evaluate: need recordings of the training, validation and test seeds in %s (run collect)'
                 % args.recordings)
    models = os.path.join(PKG, 'models')
    os.makedirs(models, exist_ok=True)
    tr, va, te = list(train.values()), list(val.values()), list(test.values())
    ablation_path = os.path.join(models, 'ablation.json')
    if args.reuse_ablation and os.path.exists(ablation_path):
        with open(ablation_path) as f:
            rows = json.load(f)['triples']
    else:
        # Ablation on subsamples (speed): training seeds fit, validation seeds score.
        sub_tr = lambda f: training.labelled_subset(tr, f, max_points=60000, seed=1)  # noqa: E731
        sub_va = lambda f: training.labelled_subset(va, f, max_points=60000, seed=2)  # noqa: E731
        rows = training.ablation(sub_tr, sub_va, CANDIDATES, size=3)
        singles = training.ablation(sub_tr, sub_va, CANDIDATES, size=1)
        plane_only = [r for r in rows if r['features'] == ['scatterness', 'linearness', 'surfaceness']]
        with open(ablation_path, 'w') as f:
            json.dump({'train_seeds': sorted(train), 'validation_seeds': sorted(val),
                       'triples': rows, 'singles': singles, 'plane_only': plane_only}, f, indent=1)
    chosen = rows[0]['features'] if args.features is None else args.features.split(',')
    if args.extend:
        chosen = extend(train, val, args.extend.split(','), models, per_world=args.per_world)
    print('ablation on the validation seeds (top 10 of %d):' % len(rows))
    for r in rows[:10]:
        print('  %-60s %.4f' % (','.join(r['features']), r['accuracy']), flush=True)

    xtr, ytr = training.labelled_subset(tr, chosen, max_points=COMMITTED_POINTS, seed=3)
    if not args.skip_sizing:
        grid = [(n, d) for n in (1, 3, 5, 10, 20) for d in (8, 14, 20)]
        xsz, ysz = training.labelled_subset(va, chosen, max_points=200000, seed=4)
        size_rows = training.sizing(xtr, ytr, xsz, ysz, grid, n_jobs=FOREST_N_JOBS)
        print('sizing on the validation seeds:')
        for r in size_rows:
            print('  trees %3d depth %3d  accuracy %.4f  predict %.1f ms / 32k points' %
                  (r['n_estimators'], r['max_depth'], r['accuracy'], r['predict_ms_32k']), flush=True)
        with open(os.path.join(models, 'sizing.json'), 'w') as f:
            json.dump(size_rows, f, indent=1)

    # Compact committed training data, then the model fitted on exactly that data.
    data_path = os.path.join(PKG, 'data', 'training_data.npz')
    np.savez_compressed(data_path, features=xtr.astype(np.float32), labels=ytr.astype(np.uint8),
                        feature_names=np.array(chosen), seeds=np.array(sorted(train)))
    forest = fit_committed(data_path)
    # The nontraversable threshold, on the validation seeds' clouds per distance band: the
    # missed-obstacle share within 4 m is what drives the robot into things, false red (worst
    # band within 8 m) is what blocks free ground; take the threshold with the fewest missed
    # obstacles whose false red stays within MAX_FALSE_RED, or (--max-missed) the least false red
    # whose missed share stays within that, or (--per-world) the one whose median validation world
    # lies furthest inside both goals (the spread between worlds dominates any pooled rate).
    if args.per_world:
        best, threshold_rows = per_world_threshold(val, forest)
        rule = ('median validation world furthest inside both goals: largest min(1 - false red / %g, '
                '1 - missed / %g)' % (MAX_FALSE_RED, MAX_MISSED))
        print('threshold on the validation worlds (median world: false red, missed; worst world: the same):')
        for r in threshold_rows:
            print('  %.2f  %.4f  %.4f  %.4f  %.4f' % (r['threshold'], r['false_red_median_world'],
                                                      r['missed_median_world'], r['false_red_worst_world'],
                                                      r['missed_worst_world']))
    else:
        tallies = training.band_tallies(va, forest, THRESHOLDS)
        best, threshold_rows = (least_false_red(tallies, args.max_missed) if args.max_missed is not None
                                else best_threshold(tallies))
        rule = ('least false red (worst band within 8 m) with missed 0-4 m <= %g' % args.max_missed
                if args.max_missed is not None else
                'fewest missed 0-4 m with false red (worst band within 8 m) <= %g' % MAX_FALSE_RED)
        print('threshold on the validation seeds (false red worst band within 8 m, missed 0-4 m):')
        for r in threshold_rows:
            print('  %.2f  %.4f  %.4f' % (r['threshold'], r['false_red_worst_within_8m'], r['missed_0_4m']))
    threshold = best['threshold']
    with open(os.path.join(models, 'threshold.json'), 'w') as f:
        json.dump({'validation_seeds': sorted(val), 'closed_loop': bool(args.closed_loop), 'rule': rule,
                   'chosen': threshold, 'rows': threshold_rows}, f, indent=1)
    forest = fit_committed(data_path, threshold)
    xte, yte = training.labelled_subset(te, chosen)
    m = training.metrics(yte, forest.predict(xte))
    total_points = int(sum(r['xyz'].shape[0] for r in tr + va + te))
    m.update({
        'features': chosen, 'forest': FOREST_PARAMS, 'nontraversable_threshold': threshold,
        'levelling': 'odometry_node (encoders + IMU with its attitude filter, sensor noise on), '
                     'as at runtime; never the ground-truth pose',
        'seeds': {'train': sorted(train), 'validation': sorted(val), 'test': sorted(test),
                  'runtime_test': seeds(args.runtime_seeds),
                  'closed_loop_recordings': bool(args.closed_loop),
                  'note': 'validation chose the features, the forest size and the threshold (on its closed-loop '
                          'clouds when closed_loop_recordings); test only reported, runtime_test judged by '
                          'bench_labels.py. Seeds 1-99 are navigation tuning seeds (1-10 bench_missions, the demo '
                          'world is seed 1); the rostest worlds are hand-written; none of them is trained or '
                          'validated on.'},
        'train_points_committed': int(xtr.shape[0]),
        'train_points_available': int(training.labelled_subset(tr, chosen)[0].shape[0]),
        'test_points': int(xte.shape[0]), 'recorded_points': total_points,
        'recorded_clouds': int(sum(len(r['centres']) for r in tr + va + te)),
        'test_indefinite_fraction': float(np.mean([1.0 - r['valid'].mean() for r in te])),
    })
    metrics_path = os.path.join(models, 'metrics.json')
    if os.path.exists(metrics_path):  # keep the runtime rates of `runtime` until measured anew
        with open(metrics_path) as f:
            old = json.load(f)
        m.update({k: v for k, v in old.items() if k.startswith('runtime')})
    with open(metrics_path, 'w') as f:
        json.dump(m, f, indent=1)
    print('test accuracy %.4f on %d points (seeds %s)' % (m['accuracy'], xte.shape[0], sorted(test)))
    figure(forest, test, chosen, os.path.join(models, 'classified_test.png'))


def threshold_rows(tallies):
    return [{'threshold': t, 'false_red_worst_within_8m': tallies[t].false_red(8.0),
             'missed_0_4m': tallies[t].missed(4.0)} for t in THRESHOLDS]


def best_threshold(tallies):
    """The threshold with the fewest missed obstacles within 4 m whose false red (worst band
    within 8 m) stays within MAX_FALSE_RED (0.5 if none does), and the rows of every threshold."""
    rows = threshold_rows(tallies)
    ok = [r for r in rows if r['false_red_worst_within_8m'] <= MAX_FALSE_RED]
    return (min(ok, key=lambda r: (r['missed_0_4m'], -r['threshold'])) if ok else
            next(r for r in rows if r['threshold'] == 0.5)), rows


def least_false_red(tallies, max_missed):
    """The threshold with the least false red (worst band within 8 m) whose missed share within
    4 m stays within max_missed (if none does, the fewest missed), and the rows of every threshold."""
    rows = threshold_rows(tallies)
    ok = [r for r in rows if r['missed_0_4m'] <= max_missed]
    return (min(ok, key=lambda r: (r['false_red_worst_within_8m'], r['threshold'])) if ok else
            min(rows, key=lambda r: r['missed_0_4m'])), rows


def per_world_threshold(val, forest):
    """training.median_world_threshold over the validation worlds one by one, and its rows."""
    rows = training.world_rows({s: training.band_tallies([r], forest, THRESHOLDS) for s, r in val.items()},
                               THRESHOLDS)
    return training.median_world_threshold(rows, MAX_FALSE_RED, MAX_MISSED), rows


def extend(train, val, base, models, steps=2, per_world=False):
    """Greedy forward selection from `base` on the validation seeds, judged by what the runtime
    goals measure: the final forest (FOREST_PARAMS, COMMITTED_POINTS training points), each at
    its best threshold; at each of `steps` steps the candidate that leaves the fewest missed
    obstacles within 4 m (false red within MAX_FALSE_RED) is added, if it cuts the missed share
    of the set so far by MIN_MISSED_GAIN. Writes models/extension.json; returns the chosen features."""
    tr, va = list(train.values()), list(val.values())

    def score(names):
        x, y = training.labelled_subset(tr, names, max_points=COMMITTED_POINTS, seed=3)
        forest = TraversabilityForest.fit(x, y, names, FOREST_PARAMS)
        if per_world:
            best, _ = per_world_threshold(val, forest)
            best = {k: v for k, v in best.items() if k != 'per_world'}
        else:
            best, _ = best_threshold(training.band_tallies(va, forest, THRESHOLDS))
        print('  %-100s threshold %.2f  false red %.4f  missed 0-4 m %.4f'
              % (','.join(names), best['threshold'], best[false_red], best[missed]), flush=True)
        return dict(best, features=names)

    false_red, missed = (('false_red_median_world', 'missed_median_world') if per_world
                         else ('false_red_worst_within_8m', 'missed_0_4m'))

    def key(row):
        return row[false_red] > MAX_FALSE_RED, row[missed]

    chosen = score(list(base))
    rows = [dict(chosen, step=0)]
    for step in range(1, steps + 1):
        tried = [dict(score(chosen['features'] + [c]), step=step) for c in CANDIDATES if c not in chosen['features']]
        rows.extend(tried)
        best = min(tried, key=key)
        if best[false_red] > MAX_FALSE_RED or best[missed] > chosen[missed] - MIN_MISSED_GAIN:
            break
        chosen = best
    with open(os.path.join(models, 'extension.json'), 'w') as f:
        json.dump({'train_seeds': sorted(train), 'validation_seeds': sorted(val), 'base': list(base),
                   'forest': FOREST_PARAMS, 'max_false_red': MAX_FALSE_RED, 'min_missed_gain': MIN_MISSED_GAIN,
                   'per_world': per_world,
                   'chosen': chosen['features'],
                   'rows': rows}, f, indent=1)
    print('extension on the validation seeds: chosen %s' % chosen['features'])
    return chosen['features']


def runtime(args):
    """The per-band runtime rates of bench_labels.py (the whole stack, test seeds) into
    models/metrics.json: `runtime` with the committed model and odometry; --before names a
    bench_labels work folder measured before (stored as `runtime_before`)."""
    sys.path.insert(0, os.path.join(HERE, 'bench'))
    import bench_labels
    from andabata_perception.label_rates import LabelTally
    work = os.path.abspath(args.work or os.path.join(WS, 'results', 'bench_labels'))
    out = os.path.join(work, 'bench.json')
    if bench_labels.main(['--out', out, '--work', work, '--seeds', args.runtime_seeds,
                          '--clouds', str(args.runtime_clouds)] + (['--reuse'] if args.reuse else [])):
        sys.exit('runtime: bench_labels.py recorded nothing')
    metrics_path = os.path.join(PKG, 'models', 'metrics.json')
    with open(metrics_path) as f:
        m = json.load(f)

    def entry(tally, note):
        return {'note': note, 'seeds': seeds(args.runtime_seeds), 'clouds': tally.clouds,
                'false_red_worst_within_8m': tally.false_red(8.0), 'missed_0_4m': tally.missed(4.0),
                'bands': [{'range_m': [lo, hi], 'ground_points': g, 'ground_labelled_nontraversable': fr,
                           'obstacle_points': o, 'obstacles_labelled_traversable': mi}
                          for lo, hi, g, fr, o, mi in tally.rows()]}
    m[args.runtime_key or 'runtime_' + args.runtime_seeds.replace('-', '_').replace(',', '_')] = entry(LabelTally.load(os.path.join(work, 'labels_all.json')),
                         'bench_labels.py: mission.launch, synchronous, noise on, publish_labels; '
                         'points/classified against the true label per point, by distance from the robot')
    if args.before:
        m['runtime_before'] = entry(LabelTally.load(os.path.join(args.before, 'labels_all.json')),
                                    'the same on main before issue 12: raw IMU attitude, the model trained '
                                    'on ground-truth-levelled clouds')
    with open(metrics_path, 'w') as f:
        json.dump(m, f, indent=1)
    print('runtime: %s updated' % metrics_path)


def diagnose(args):
    """How much of the runtime error the pose makes: the same seeded drive in each test world,
    the scans levelled by (a) the raw IMU attitude, (b) the odometry with its attitude filter,
    (c) the ground-truth pose; the classifier of --model labels them (default: the committed one).
    Writes models/pose_diagnosis.json and prints one table per pose."""
    from andabata_perception.label_rates import LabelTally
    os.makedirs(args.recordings, exist_ok=True)
    model = ['model:=%s' % os.path.abspath(args.model)] if args.model else []
    poses = {'odometry_raw_attitude': ['pose:=odometry', 'attitude_tau_roll_pitch:=0', 'attitude_tau_yaw:=0'],
             'odometry_filtered_attitude': ['pose:=odometry'],
             'ground_truth': ['pose:=ground_truth']}
    result = {'model': args.model or 'committed', 'seeds': seeds(args.test_seeds), 'poses': {}}
    for name, launch_args in poses.items():
        total = LabelTally()
        for seed in seeds(args.test_seeds):
            out = os.path.abspath(os.path.join(args.recordings, 'diag_%s_%d.json' % (name, seed)))
            if not (args.reuse and os.path.exists(out)):
                record(args, seed, 'diag_%s_%d' % (name, seed),
                       launch_args + model + ['classifier:=true', 'labels_output:=%s' % out,
                                              'clouds:=%d' % args.runtime_clouds])
            if os.path.exists(out):
                total.add_tally(LabelTally.load(out))
        print('%s (%d clouds):\n%s' % (name, total.clouds, total.table()), flush=True)
        result['poses'][name] = total.to_dict()
        result['poses'][name].update({'false_red_worst_within_8m': total.false_red(8.0),
                                      'missed_0_4m': total.missed(4.0)})
    with open(os.path.join(PKG, 'models', 'pose_diagnosis%s.json' % args.suffix), 'w') as f:
        json.dump(result, f, indent=1)


def fixture_cloud(test):
    """(seed, cloud index) of the held-out scan used as fixture and figure: in the first held-out
    world, the recorded scan with the most nontraversable points (rocks, trees in view)."""
    seed = sorted(test)[0]
    rec = test[seed]
    counts = [int(np.sum((rec['cloud'] == i) & (rec['label'] == 2))) if 'levelled_%d' % i in rec else -1
              for i in range(len(rec['centres']))]
    return seed, int(np.argmax(counts))


def figure(forest, test, chosen, path):
    from andabata_msgs.msg import PointLabel
    seed, cloud = fixture_cloud(test)
    rec = test[seed]
    sel = rec['cloud'] == cloud
    cols = [rec['feature_names'].index(n) for n in chosen]
    labels = np.full(sel.sum(), PointLabel.INDEFINITE, np.uint32)
    valid = rec['valid'][sel] != 0
    labels[valid] = forest.predict(rec['features'][sel][valid][:, cols])
    truth = rec['label'][sel][valid]
    known = np.isin(truth, training.CLASSES)
    acc = float((labels[valid][known] == truth[known]).mean())
    training.plot_top_view(rec['xyz'][sel], labels, rec['centres'][cloud], path,
                           'held-out world seed %d, scan %d: %d points, accuracy %.3f'
                           % (seed, cloud, int(sel.sum()), acc))
    print('figure: %s' % path)


def tables(args):
    """Markdown tables of models/ablation.json, sizing.json and metrics.json (for the README)."""
    models = os.path.join(PKG, 'models')
    with open(os.path.join(models, 'ablation.json')) as f:
        ab = json.load(f)

    def row(r, note=''):
        t, n = r['classes']['traversable'], r['classes']['nontraversable']
        return '| %s%s | %.4f | %.3f / %.3f | %.3f / %.3f |' % (', '.join(r['features']), note, r['accuracy'],
                                                             t['precision'], t['recall'], n['precision'], n['recall'])
    print('| features | validation accuracy | traversable P / R | nontraversable P / R |')
    print('|---|---|---|---|')
    for r in ab['triples'][:args.top]:
        print(row(r))
    print('| ... | | | |')
    for r in ab['plane_only']:
        print(row(r, ' (plane-only set)'))
    print(row(ab['triples'][-1], ' (worst triple)'))
    print()
    print('| single feature | validation accuracy |')
    print('|---|---|')
    for r in ab['singles']:
        print('| %s | %.4f |' % (r['features'][0], r['accuracy']))
    print()
    with open(os.path.join(models, 'sizing.json')) as f:
        sz = json.load(f)
    print('| trees | max depth | validation accuracy | predict 32,000 points (ms) | nodes |')
    print('|---|---|---|---|---|')
    for r in sz:
        print('| %d | %d | %.4f | %.1f | %d |' % (r['n_estimators'], r['max_depth'], r['accuracy'],
                                                r['predict_ms_32k'], r['nodes']))


def fit_committed(data_path=None, threshold=None):
    """The model from the committed data; the threshold of models/threshold.json unless given."""
    data_path = data_path or os.path.join(PKG, 'data', 'training_data.npz')
    if threshold is None:
        path = os.path.join(PKG, 'models', 'threshold.json')
        threshold = json.load(open(path))['chosen'] if os.path.exists(path) else 0.5
    x, y, names = load_training_data(data_path)
    forest = TraversabilityForest.fit(x, y, names, FOREST_PARAMS, threshold)
    out = os.path.join(PKG, 'models', 'traversability_forest.pkl.gz')
    forest.save(out)
    print('fit: %s from %d points of %s, features %s, nontraversable threshold %.2f'
          % (out, len(y), data_path, names, threshold))
    return forest


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('command', choices=['collect', 'evaluate', 'fit', 'all', 'tables', 'runtime', 'diagnose'])
    p.add_argument('--top', type=int, default=8, help='tables: ablation rows shown')
    p.add_argument('--recordings', default=os.path.join(WS, 'results', 'training'))
    p.add_argument('--train-seeds', default=TRAIN_SEEDS)
    p.add_argument('--validation-seeds', default=VALIDATION_SEEDS)
    p.add_argument('--test-seeds', default=TEST_SEEDS)
    p.add_argument('--closed-loop', default=None,
                   help='evaluate: folder of closed-loop recordings (bench_labels.py --record: seed_N.npz): '
                        'training seeds found there are trained on as well, validation seeds chosen on alone')
    p.add_argument('--max-missed', type=float, default=None,
                   help='evaluate: threshold = least false red with at most this missed share within 4 m on the '
                        'validation seeds (default: fewest missed with false red <= %g)' % MAX_FALSE_RED)
    p.add_argument('--per-world', action='store_true',
                   help='evaluate: choose the features (--extend) and the threshold on the median validation world '
                        '(the threshold: furthest inside both goals), not on the pooled validation worlds')
    p.add_argument('--clouds', type=int, default=8, help='3D scans recorded per world')
    p.add_argument('--timeout', type=int, default=900, help='s of wall time per world')
    p.add_argument('--features', default=None, help='comma-separated; default: best of the ablation')
    p.add_argument('--extend', default=None,
                   help='evaluate: comma-separated base features; add, greedily, up to two other candidates that '
                        'leave the fewest missed obstacles within 4 m on the validation seeds (models/extension.json)')
    p.add_argument('--force', action='store_true', help='re-record worlds already recorded')
    p.add_argument('--reuse-ablation', action='store_true', help='evaluate: keep models/ablation.json')
    p.add_argument('--skip-sizing', action='store_true', help='evaluate: keep models/sizing.json')
    p.add_argument('--runtime-seeds', default=RUNTIME_SEEDS, help='runtime: bench_labels.py worlds')
    p.add_argument('--runtime-key', default=None,
                   help='runtime: key of models/metrics.json written (default runtime_<seeds>, e.g. runtime_303_305)')
    p.add_argument('--runtime-clouds', type=int, default=20, help='runtime, diagnose: 3D scans per world')
    p.add_argument('--work', default=None, help='runtime: bench_labels.py work folder')
    p.add_argument('--before', default=None, help='runtime: bench_labels.py work folder measured before')
    p.add_argument('--reuse', action='store_true', help='runtime, diagnose: reuse counts already recorded')
    p.add_argument('--model', default=None, help='diagnose: model file (default: the committed one)')
    p.add_argument('--suffix', default='', help='diagnose: models/pose_diagnosis<suffix>.json')
    args = p.parse_args()
    if args.command in ('collect', 'all'):
        collect(args)
    if args.command in ('evaluate', 'all'):
        evaluate(args)
    if args.command == 'fit':
        fit_committed()
    if args.command == 'tables':
        tables(args)
    if args.command == 'runtime':
        runtime(args)
    if args.command == 'diagnose':
        diagnose(args)


if __name__ == '__main__':
    main()
