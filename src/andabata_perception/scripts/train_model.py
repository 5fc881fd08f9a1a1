#!/usr/bin/env python3
"""Reproducible training of the traversability forest (what `make model` runs).

  train_model.py collect  run the simulator with labels in seeded generated worlds, drive the
                          robot, record the clouds of the C++ nodes (one npz per seed)
  train_model.py evaluate feature ablation and forest sizing on train seeds vs held-out seeds;
                          writes the model, models/metrics.json, the tables and the figure,
                          and the compact committed training data
  train_model.py fit      refit the model from the committed training data only (seconds)
  train_model.py all      collect, then evaluate
  train_model.py tables   print the README's tables from models/*.json

Seeds 1..8 train, 9..12 are held out by default. Recordings go to results/training/."""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

from andabata_perception import training
from andabata_perception.traversability_forest import TraversabilityForest, load_training_data

PKG = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WS = os.path.dirname(os.path.dirname(PKG))
CANDIDATES = ['scatterness', 'linearness', 'surfaceness', 'normal_verticality', 'line_verticality',
              'height_range', 'height_above_min', 'relative_height', 'height_above_sensor']
# Chosen by the ablation and sizing tables (README); `evaluate` prints them anew.
FOREST_PARAMS = {'n_estimators': 5, 'max_depth': 14, 'min_samples_leaf': 5, 'random_state': 0}
FOREST_N_JOBS = 1  # prediction threads, as config/perception.yaml (threads cost more than they save)
COMMITTED_POINTS = 150000  # training points kept in data/training_data.npz (~1 MB)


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


def collect(args):
    os.makedirs(args.recordings, exist_ok=True)
    for seed in seeds(args.train_seeds) + seeds(args.test_seeds):
        out = os.path.join(args.recordings, 'seed_%d.npz' % seed)
        if os.path.exists(out) and not args.force:
            print('collect: %s exists, kept (--force to redo)' % out)
            continue
        world = os.path.join(args.recordings, 'world_%d.yaml' % seed)
        subprocess.run([executable('andabata_bullet_sim', 'generate_world'), '--seed', str(seed), '--out', world],
                       check=True)
        port = 11400 + seed % 500
        env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost')
        cmd = ['roslaunch', '--port', str(port), 'andabata_perception', 'training.launch',
               'world:=%s' % os.path.abspath(world), 'seed:=%d' % seed, 'output:=%s' % os.path.abspath(out),
               'clouds:=%d' % args.clouds]
        print('collect: seed %d: %s' % (seed, ' '.join(cmd)), flush=True)
        t0 = time.time()
        with open(os.path.join(args.recordings, 'seed_%d.log' % seed), 'w') as log:
            try:
                subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, timeout=args.timeout)
            except subprocess.TimeoutExpired:
                print('collect: seed %d timed out after %d s' % (seed, args.timeout))
        print('collect: seed %d done in %.0f s: %s' % (seed, time.time() - t0,
                                                        'ok' if os.path.exists(out) else 'NO RECORDING'))


def load(args, which):
    recs = {}
    for seed in seeds(which):
        path = os.path.join(args.recordings, 'seed_%d.npz' % seed)
        if os.path.exists(path):
            recs[seed] = training.load_recording(path)
        else:
            print('evaluate: no recording for seed %d (%s)' % (seed, path))
    return recs


def evaluate(args):
    train, test = load(args, args.train_seeds), load(args, args.test_seeds)
    if not train or not test:
        sys.exit('evaluate: need recordings of train and held-out seeds in %s (run collect)' % args.recordings)
    models = os.path.join(PKG, 'models')
    os.makedirs(models, exist_ok=True)
    tr = list(train.values())
    te = list(test.values())
    ablation_path = os.path.join(models, 'ablation.json')
    if args.reuse_ablation and os.path.exists(ablation_path):
        with open(ablation_path) as f:
            rows = json.load(f)['triples']
    else:
        # Ablation on a subsample (speed); final numbers on every held-out point.
        sub_tr = lambda f: training.labelled_subset(tr, f, max_points=60000, seed=1)  # noqa: E731
        sub_te = lambda f: training.labelled_subset(te, f, max_points=60000, seed=2)  # noqa: E731
        rows = training.ablation(sub_tr, sub_te, CANDIDATES, size=3)
        singles = training.ablation(sub_tr, sub_te, CANDIDATES, size=1)
        plane_only = [r for r in rows if r['features'] == ['scatterness', 'linearness', 'surfaceness']]
        with open(ablation_path, 'w') as f:
            json.dump({'triples': rows, 'singles': singles, 'plane_only': plane_only}, f, indent=1)
    chosen = rows[0]['features'] if args.features is None else args.features.split(',')
    print('ablation (top 10 of %d):' % len(rows))
    for r in rows[:10]:
        print('  %-60s %.4f' % (','.join(r['features']), r['accuracy']), flush=True)

    xtr, ytr = training.labelled_subset(tr, chosen, max_points=COMMITTED_POINTS, seed=3)
    xte, yte = training.labelled_subset(te, chosen)
    grid = [(n, d) for n in (1, 3, 5, 10, 20, 40) for d in (8, 14, 20)]
    xsz, ysz = training.labelled_subset(te, chosen, max_points=200000, seed=4)
    size_rows = training.sizing(xtr, ytr, xsz, ysz, grid, n_jobs=FOREST_N_JOBS)
    print('sizing:')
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
    pred = forest.predict(xte)
    m = training.metrics(yte, pred)
    total_points = int(sum(r['xyz'].shape[0] for r in tr + te))
    m.update({
        'features': chosen, 'forest': FOREST_PARAMS,
        'train_seeds': sorted(train), 'held_out_seeds': sorted(test),
        'train_points_committed': int(xtr.shape[0]),
        'train_points_available': int(training.labelled_subset(tr, chosen)[0].shape[0]),
        'held_out_points': int(xte.shape[0]), 'recorded_points': total_points,
        'recorded_clouds': int(sum(len(r['centres']) for r in tr + te)),
        'held_out_indefinite_fraction': float(np.mean([1.0 - r['valid'].mean() for r in te])),
    })
    with open(os.path.join(models, 'metrics.json'), 'w') as f:
        json.dump(m, f, indent=1)
    print('held-out accuracy %.4f on %d points (seeds %s)' % (m['accuracy'], xte.shape[0], sorted(test)))
    figure(forest, test, chosen, os.path.join(models, 'classified_heldout.png'))
    write_fixture(test, os.path.join(PKG, 'data', 'fixture_scan.npz'))


def fixture_cloud(test):
    """(seed, cloud index) of the held-out scan used as fixture and figure: in the first held-out
    world, the recorded scan with the most nontraversable points (rocks, trees in view)."""
    seed = sorted(test)[0]
    rec = test[seed]
    counts = [int(np.sum((rec['cloud'] == i) & (rec['label'] == 2))) if 'levelled_%d' % i in rec else -1
              for i in range(len(rec['centres']))]
    return seed, int(np.argmax(counts))


def write_fixture(test, path):
    seed, cloud = fixture_cloud(test)
    rec = test[seed]
    np.savez_compressed(path, xyz=rec['levelled_%d' % cloud], label=rec['levelled_label_%d' % cloud],
                        centre=rec['centres'][cloud], seed=seed, cloud=cloud)
    print('fixture: %s: seed %d scan %d, %d points' % (path, seed, cloud, rec['levelled_%d' % cloud].shape[0]))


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
    print('| features | held-out accuracy | traversable P / R | nontraversable P / R |')
    print('|---|---|---|---|')
    for r in ab['triples'][:args.top]:
        print(row(r))
    print('| ... | | | |')
    for r in ab['plane_only']:
        print(row(r, ' (plane-only set)'))
    print(row(ab['triples'][-1], ' (worst triple)'))
    print()
    print('| single feature | held-out accuracy |')
    print('|---|---|')
    for r in ab['singles']:
        print('| %s | %.4f |' % (r['features'][0], r['accuracy']))
    print()
    with open(os.path.join(models, 'sizing.json')) as f:
        sz = json.load(f)
    print('| trees | max depth | held-out accuracy | predict 32,000 points (ms) | nodes |')
    print('|---|---|---|---|---|')
    for r in sz:
        print('| %d | %d | %.4f | %.1f | %d |' % (r['n_estimators'], r['max_depth'], r['accuracy'],
                                                r['predict_ms_32k'], r['nodes']))


def fit_committed(data_path=None):
    data_path = data_path or os.path.join(PKG, 'data', 'training_data.npz')
    x, y, names = load_training_data(data_path)
    forest = TraversabilityForest.fit(x, y, names, FOREST_PARAMS)
    out = os.path.join(PKG, 'models', 'traversability_forest.pkl.gz')
    forest.save(out)
    print('fit: %s from %d points of %s, features %s' % (out, len(y), data_path, names))
    return forest


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('command', choices=['collect', 'evaluate', 'fit', 'all', 'tables'])
    p.add_argument('--top', type=int, default=8, help='tables: ablation rows shown')
    p.add_argument('--recordings', default=os.path.join(WS, 'results', 'training'))
    p.add_argument('--train-seeds', default='1-8')
    p.add_argument('--test-seeds', default='9-12')
    p.add_argument('--clouds', type=int, default=6, help='3D scans recorded per world')
    p.add_argument('--timeout', type=int, default=900, help='s of wall time per world')
    p.add_argument('--features', default=None, help='comma-separated; default: best of the ablation')
    p.add_argument('--force', action='store_true', help='re-record worlds already recorded')
    p.add_argument('--reuse-ablation', action='store_true', help='evaluate: keep models/ablation.json')
    args = p.parse_args()
    if args.command in ('collect', 'all'):
        collect(args)
    if args.command in ('evaluate', 'all'):
        evaluate(args)
    if args.command == 'fit':
        fit_committed()
    if args.command == 'tables':
        tables(args)


if __name__ == '__main__':
    main()
