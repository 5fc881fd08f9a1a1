"""Training and evaluation of the traversability forest on recorded feature clouds (no rospy).

A recording (one npz per simulated world, written by nodes/training_recorder_node.py) holds
the points of every feature cloud the C++ feature_extractor published with all candidate
features: xyz, features (N x F, names in `feature_names`), valid, label (ground truth),
cloud (index of the cloud each point came from), centres (scan centre of every cloud)."""
import itertools
import time

import numpy as np
from sklearn.metrics import accuracy_score, confusion_matrix, precision_recall_fscore_support

from andabata_msgs.msg import PointLabel

from andabata_perception.label_rates import LabelTally
from andabata_perception.traversability_forest import train_forest

CLASSES = (PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE)
CLASS_NAMES = {PointLabel.TRAVERSABLE: 'traversable', PointLabel.NONTRAVERSABLE: 'nontraversable'}


def load_recording(path):
    with np.load(path, allow_pickle=False) as d:
        rec = {k: d[k] for k in d.files}
    rec['feature_names'] = [str(n) for n in rec['feature_names']]
    return rec


def concat_recordings(recordings):
    """One recording of the clouds of several (the same feature names), clouds renumbered in order."""
    names = recordings[0]['feature_names']
    if any(r['feature_names'] != names for r in recordings):
        raise ValueError('recordings with different feature names cannot be joined')
    out = {'feature_names': names}
    for key in ('xyz', 'features', 'valid', 'label', 'centres'):
        out[key] = np.concatenate([r[key] for r in recordings])
    first = np.cumsum([0] + [len(r['centres']) for r in recordings])
    out['cloud'] = np.concatenate([r['cloud'].astype(np.int64) + k for r, k in zip(recordings, first)]
                                  ).astype(np.uint16)
    for r, k in zip(recordings, first):
        for i in range(len(r['centres'])):
            for key in ('levelled_%d', 'levelled_label_%d'):
                if key % i in r:
                    out[key % (k + i)] = r[key % i]
    return out


def labelled_subset(recordings, feature_names, max_points=None, seed=0):
    """(X, y) of the valid points with a ground-truth class, from one or more recordings.

    max_points: subsample uniformly (fixed seed) to at most this many points."""
    xs, ys = [], []
    for rec in recordings:
        columns = [rec['feature_names'].index(n) for n in feature_names]
        keep = (rec['valid'] != 0) & np.isin(rec['label'], CLASSES)
        xs.append(rec['features'][keep][:, columns].astype(np.float32))
        ys.append(rec['label'][keep].astype(np.int64))
    x = np.concatenate(xs) if xs else np.zeros((0, len(feature_names)), np.float32)
    y = np.concatenate(ys) if ys else np.zeros(0, np.int64)
    if max_points is not None and x.shape[0] > max_points:
        pick = np.sort(np.random.default_rng(seed).choice(x.shape[0], max_points, replace=False))
        x, y = x[pick], y[pick]
    return x, y


def metrics(y_true, y_pred):
    """Accuracy, per-class precision/recall/F1/support, confusion matrix (rows = truth)."""
    labels = list(CLASSES)
    p, r, f, s = precision_recall_fscore_support(y_true, y_pred, labels=labels, zero_division=0)
    return {
        'accuracy': float(accuracy_score(y_true, y_pred)) if len(y_true) else float('nan'),
        'classes': {CLASS_NAMES[c]: {'precision': float(p[i]), 'recall': float(r[i]), 'f1': float(f[i]),
                                     'support': int(s[i])} for i, c in enumerate(labels)},
        'confusion_matrix': {'labels': [CLASS_NAMES[c] for c in labels],
                             'rows_truth_cols_predicted': confusion_matrix(y_true, y_pred, labels=labels).tolist()},
    }


def ablation(train, test, candidates, size=3, params=None):
    """Held-out metrics of a forest for every subset of `size` candidate features, best first."""
    params = params or {'n_estimators': 10, 'max_depth': 12, 'min_samples_leaf': 5}
    rows = []
    for subset in itertools.combinations(candidates, size):
        xtr, ytr = train(list(subset))
        xte, yte = test(list(subset))
        forest = train_forest(xtr, ytr, **params)
        m = metrics(yte, forest.predict(xte))
        rows.append({'features': list(subset), **m})
    rows.sort(key=lambda row: -row['accuracy'])
    return rows


def time_prediction(forest, x, points, repeats=9):
    """Median seconds to predict `points` rows (tiled from x)."""
    reps = int(np.ceil(points / max(1, x.shape[0])))
    batch = np.tile(x, (reps, 1))[:points]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        forest.predict(batch)
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def sizing(xtr, ytr, xte, yte, grid, points=32000, n_jobs=2):
    """Held-out accuracy and prediction latency for 32,000 points of forests in `grid`."""
    rows = []
    for n_estimators, max_depth in grid:
        forest = train_forest(xtr, ytr, n_estimators=n_estimators, max_depth=max_depth, min_samples_leaf=5)
        acc = float(accuracy_score(yte, forest.predict(xte)))
        forest.n_jobs = n_jobs
        forest.predict(xte[:1000])  # warm-up
        ms = 1000.0 * time_prediction(forest, xte, points)
        nodes = int(sum(t.tree_.node_count for t in forest.estimators_))
        rows.append({'n_estimators': n_estimators, 'max_depth': max_depth, 'accuracy': acc,
                     'predict_ms_32k': ms, 'nodes': nodes})
    return rows


def plot_top_view(xyz, labels, centre, path, title=''):
    """Top view of a classified scan: traversable green, nontraversable red, indefinite blue."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    colours = {PointLabel.TRAVERSABLE: ('#1a9a1a', 'traversable'),
               PointLabel.NONTRAVERSABLE: ('#d62020', 'nontraversable'),
               PointLabel.INDEFINITE: ('#2040e0', 'indefinite')}
    fig, ax = plt.subplots(figsize=(7, 7), dpi=110)
    for label, (colour, name) in colours.items():
        sel = labels == label
        ax.scatter(xyz[sel, 0] - centre[0], xyz[sel, 1] - centre[1], s=0.6, c=colour,
                   label='%s (%d)' % (name, int(sel.sum())), linewidths=0)
    ax.plot([0], [0], 'k+', markersize=12)
    ax.set_aspect('equal')
    ax.set_xlim(-12.5, 12.5)
    ax.set_ylim(-12.5, 12.5)
    ax.set_xlabel('east from scan centre (m)')
    ax.set_ylabel('north from scan centre (m)')
    ax.set_title(title)
    ax.legend(loc='upper right', markerscale=12, fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def band_tallies(recordings, forest, thresholds):
    """{threshold: LabelTally} of a TraversabilityForest on recordings: every valid point labelled
    with each nontraversable threshold, counted per band of horizontal distance from its cloud's
    scan centre, as label_recorder counts at runtime (indefinite points: neither red nor green)."""
    tallies = {t: LabelTally() for t in thresholds}
    for rec in recordings:
        columns = [rec['feature_names'].index(n) for n in forest.feature_names]
        valid = rec['valid'] != 0
        share = np.zeros(len(valid))
        if valid.any():
            share[valid] = forest.nontraversable_share(rec['features'][valid][:, columns])
        for t, tally in tallies.items():
            pred = np.where(valid, forest.nontraversable_share_to_labels(share, t), PointLabel.INDEFINITE)
            for i, centre in enumerate(rec['centres']):
                sel = rec['cloud'] == i
                tally.add(rec['xyz'][sel][:, :2], rec['label'][sel], pred[sel], centre[:2])
    return tallies


def world_rows(world_tallies, thresholds):
    """Per threshold, the runtime rates of every validation world and of the median and worst
    world. world_tallies: {seed: {threshold: LabelTally}} (band_tallies of each world alone).
    The spread between worlds (missed 0.004-0.68 in one set) is larger than the gap between
    models, so a pooled rate is one world's accident; the median world is not."""
    rows = []
    for t in thresholds:
        rates = {s: (tallies[t].false_red(8.0), tallies[t].missed(4.0)) for s, tallies in world_tallies.items()}
        # a world without ground or obstacles near the robot has no rate (None): left out
        false_red = [fr for fr, _ in rates.values() if fr is not None] or [0.0]
        missed = [mi for _, mi in rates.values() if mi is not None] or [0.0]
        rows.append({'threshold': t,
                     'false_red_median_world': float(np.median(false_red)),
                     'false_red_worst_world': float(max(false_red)),
                     'missed_median_world': float(np.median(missed)),
                     'missed_worst_world': float(max(missed)),
                     'per_world': {str(s): [fr, mi] for s, (fr, mi) in sorted(rates.items())}})
    return rows


def median_world_threshold(rows, max_false_red, max_missed):
    """The row whose median validation world lies furthest inside both runtime goals: the
    largest of min(1 - false red / max_false_red, 1 - missed / max_missed) over the rows, false
    red = worst band within 8 m, missed = obstacle points within 4 m (ties: the higher threshold).
    A limit on one rate alone (fewest missed with false red <= x) lets the other take what is left."""
    def margin(r):
        return min(1.0 - r['false_red_median_world'] / max_false_red, 1.0 - r['missed_median_world'] / max_missed)
    return max(rows, key=lambda r: (margin(r), r['threshold']))
