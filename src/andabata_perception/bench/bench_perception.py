#!/usr/bin/env python3
"""Benchmark of the perception pipeline on the committed simulator scan (data/fixture_scan.npz).

  .venv/bin/python3 src/andabata_perception/bench/bench_perception.py --out FILE

perception.features_ms          C++ core with the configured search backend and features
                                (config/perception.yaml, 2 OpenMP threads), median
perception.features_ms_<backend>  the same with each search backend (kdtree, octree, nanoflann),
                                timed in turn in the same run (round robin over the repeats)
perception.features_default_vs_fastest  features_ms / the fastest backend's (budget <= 1.10)
perception.baseline_features_ms the same features with numpy/scipy cKDTree, same cloud, same run
perception.classifier_ms        forest prediction + indefinite handling of the classifier node
perception.assembler_ms_per_scan2d  per 2D scan: two TF lookups and the per-beam projection
perception.points               points of the cloud
Needs a built workspace (devel/lib/andabata_perception/perception_core_bench)."""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = os.path.dirname(HERE)
WS = os.path.dirname(os.path.dirname(PKG))
sys.path.insert(0, os.path.join(PKG, 'src'))

from andabata_perception.point_classification import classify_points  # noqa: E402
from andabata_perception.reference_features import NAMES, compute_features  # noqa: E402
from andabata_perception.traversability_forest import TraversabilityForest  # noqa: E402

BACKENDS = ['kdtree', 'octree', 'nanoflann']  # search_backend values (neighbour_search.h)


def median_ms(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1000.0 * float(np.median(times))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--out', required=True)
    p.add_argument('--repeats', type=int, default=15)
    p.add_argument('--fixture', default=os.path.join(PKG, 'data', 'fixture_scan.npz'))
    p.add_argument('--binary', default=os.path.join(WS, 'devel', 'lib', 'andabata_perception',
                                                    'perception_core_bench'))
    args = p.parse_args()
    with np.load(args.fixture) as d:
        xyz, centre = d['xyz'].astype(np.float32), d['centre'].astype(np.float64)
    with open(os.path.join(PKG, 'config', 'perception.yaml')) as f:
        config = yaml.safe_load(f)
    extractor = config['feature_extractor']
    default = extractor['search_backend']
    backends = [default] + [b for b in BACKENDS if b != default]  # the default's result is written out

    with tempfile.TemporaryDirectory() as tmp:
        cloud_file, feat_file = os.path.join(tmp, 'cloud.f32'), os.path.join(tmp, 'features.f32')
        xyz.tofile(cloud_file)
        res = subprocess.run([args.binary, 'features', cloud_file] + ['%.9g' % c for c in centre] +
                             [str(args.repeats), feat_file, ','.join(backends),
                              repr(float(extractor['octree_resolution'])), ','.join(extractor['features']),
                              repr(float(extractor['context_radius'])), repr(float(extractor['context_cell']))],
                             check=True, capture_output=True, text=True)
        cpp = json.loads(res.stdout)
        for b in backends:
            if cpp['differing_' + b]:
                print('bench: %d points differ between the %s and %s backends (summation order)'
                      % (cpp['differing_' + b], default, b), file=sys.stderr)
        rows = np.fromfile(feat_file, dtype=np.float32).reshape(-1, 2 + len(NAMES))
        res = subprocess.run([args.binary, 'assembler', '400'], check=True, capture_output=True, text=True)
        assembler = json.loads(res.stdout)

    baseline_ms = median_ms(lambda: compute_features(xyz, centre), max(3, args.repeats // 3))

    forest = TraversabilityForest.load(os.path.join(PKG, 'models', 'traversability_forest.pkl.gz'),
                                       os.path.join(PKG, 'data', 'training_data.npz'))
    forest.forest.n_jobs = config['traversability_classifier']['n_jobs']  # as the node
    n = rows.shape[0]
    dtype = [('x', np.float32), ('y', np.float32), ('z', np.float32)] + \
        [(name, np.float32) for name in forest.feature_names] + [('valid', np.uint8)]
    points = np.zeros(n, dtype=dtype)
    index = rows[:, 0].astype(np.int64)
    for i, axis in enumerate('xyz'):
        points[axis] = xyz[index, i]
    for name in forest.feature_names:
        points[name] = rows[:, 1 + NAMES.index(name)]
    points['valid'] = rows[:, -1].astype(np.uint8)
    classify_points(points, forest)  # warm-up (thread pool)
    classifier_ms = median_ms(lambda: classify_points(points, forest), args.repeats)

    out = {
        'perception.points': int(xyz.shape[0]),
        'perception.features_ms': round(cpp['features_ms'], 2),
        'perception.features_default_vs_fastest': round(
            cpp['features_ms'] / min(cpp['features_ms_' + b] for b in backends), 3),
        'perception.baseline_features_ms': round(baseline_ms, 2),
        'perception.classifier_ms': round(classifier_ms, 2),
        'perception.assembler_ms_per_scan2d': round(assembler['assembler_ms_per_scan2d'], 4),
    }
    for b in backends:
        out['perception.features_ms_' + b] = round(cpp['features_ms_' + b], 2)
    print('bench: nanoflann backend = %s' % cpp['nanoflann_impl'], file=sys.stderr)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, 'w') as f:
        json.dump(out, f, indent=2, sort_keys=True)
    print(json.dumps(out, indent=2, sort_keys=True))


if __name__ == '__main__':
    main()
