"""Training helpers: dataset selection, metrics, ablation ranking, the top-view figure."""
import numpy as np
import pytest

from andabata_msgs.msg import PointLabel
from andabata_perception import training
from andabata_perception.label_rates import LabelTally

ALL = ['scatterness', 'normal_verticality', 'height_range', 'noise']


def recording(n=3000, seed=0):
    rng = np.random.default_rng(seed)
    label = rng.choice([PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE, PointLabel.NONE], n).astype(np.uint8)
    ground = label == PointLabel.TRAVERSABLE
    f = np.empty((n, 4), np.float32)
    f[:, 0] = rng.uniform(0, 0.3, n)                         # useless
    # Each informative feature alone overlaps between the classes; together they separate them.
    f[:, 1] = np.where(ground, rng.uniform(0.6, 1, n), rng.uniform(0, 0.8, n))
    f[:, 2] = np.where(ground, rng.uniform(0, 0.1, n), rng.uniform(0.05, 0.5, n))
    f[:, 3] = rng.normal(size=n)
    valid = (rng.uniform(size=n) > 0.1).astype(np.uint8)
    return {'feature_names': ALL, 'features': f, 'label': label, 'valid': valid}


def test_labelled_subset_keeps_valid_points_with_a_class():
    rec = recording()
    x, y = training.labelled_subset([rec], ['height_range', 'scatterness'])
    expected = (rec['valid'] == 1) & np.isin(rec['label'], training.CLASSES)
    assert x.shape == (expected.sum(), 2)
    assert (x[:, 0] == rec['features'][expected][:, 2]).all()
    xs, ys = training.labelled_subset([rec, recording(seed=1)], ['noise'], max_points=500)
    assert xs.shape == (500, 1) and set(np.unique(ys)) <= set(training.CLASSES)


def test_metrics_of_known_predictions():
    t, n = PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE
    m = training.metrics(np.array([t, t, t, n]), np.array([t, t, n, n]))
    assert m['accuracy'] == 0.75
    assert m['classes']['traversable']['precision'] == 1.0
    assert abs(m['classes']['traversable']['recall'] - 2 / 3) < 1e-9
    assert m['classes']['nontraversable']['precision'] == 0.5
    assert m['confusion_matrix']['rows_truth_cols_predicted'] == [[2, 1], [0, 1]]


def test_ablation_ranks_informative_features_first():
    train, test = recording(seed=2), recording(seed=3)
    rows = training.ablation(lambda f: training.labelled_subset([train], f),
                             lambda f: training.labelled_subset([test], f), ALL, size=2,
                             params={'n_estimators': 5, 'max_depth': 6, 'min_samples_leaf': 2})
    assert len(rows) == 6
    assert rows[0]['features'] == ['normal_verticality', 'height_range']
    assert rows[0]['accuracy'] > rows[-1]['accuracy']
    assert rows[-1]['features'] == ['scatterness', 'noise']


def test_top_view_png(tmp_path):
    xyz = np.random.default_rng(0).uniform(-10, 10, (300, 3))
    labels = np.repeat([PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE, PointLabel.INDEFINITE], 100)
    path = tmp_path / 'top.png'
    training.plot_top_view(xyz, labels, np.zeros(3), str(path), 'test')
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_band_tallies_count_like_the_runtime_recorder():
    from andabata_perception.traversability_forest import TraversabilityForest
    rng = np.random.default_rng(0)
    n = 400
    label = np.where(np.arange(n) % 2 == 0, PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE)
    feats = np.where(label[:, None] == PointLabel.TRAVERSABLE, 0.0, 1.0) + rng.normal(0, 0.01, (n, 1))
    forest = TraversabilityForest.fit(feats.astype(np.float32), label, ['f'],
                                      {'n_estimators': 3, 'max_depth': 3, 'random_state': 0})
    xyz = np.zeros((n, 3), np.float32)
    xyz[:, 0] = 100.0 + np.linspace(0.0, 11.9, n)    # 0-12 m east of the scan centre
    rec = {'feature_names': ['f'], 'features': feats.astype(np.float32), 'xyz': xyz,
           'valid': np.r_[np.zeros(10, np.uint8), np.ones(n - 10, np.uint8)], 'label': label.astype(np.uint8),
           'cloud': np.zeros(n, np.uint16), 'centres': np.array([[100.0, 0.0, 1.0]], np.float32)}
    t = training.band_tallies([rec], forest, (0.5,))[0.5]
    assert t.clouds == 1
    assert int(t.counts['ground'].sum()) == n // 2        # invalid points still counted as ground...
    assert int(t.counts['ground_red'].sum()) == 0         # ...but indefinite: never red
    assert t.false_red(8.0) == 0.0 and t.missed(4.0) == 0.0


def test_concat_recordings_renumbers_the_clouds():
    a, b = recording(seed=0), recording(seed=1)
    for rec, clouds in ((a, 2), (b, 3)):
        rec['cloud'] = (np.arange(len(rec['label'])) % clouds).astype(np.uint16)
        rec['centres'] = np.arange(clouds * 3, dtype=np.float32).reshape(clouds, 3)
        rec['xyz'] = np.zeros((len(rec['label']), 3), np.float32)
        rec['levelled_1'] = np.ones((4, 3), np.float32)
    both = training.concat_recordings([a, b])
    n = len(a['label'])
    assert both['features'].shape == (n + len(b['label']), 4)
    assert (both['cloud'][:n] == a['cloud']).all() and (both['cloud'][n:] == b['cloud'] + 2).all()
    assert (both['centres'][2:] == b['centres']).all()
    assert sorted(k for k in both if k.startswith('levelled_')) == ['levelled_1', 'levelled_3']
    b['feature_names'] = ALL[::-1]
    with pytest.raises(ValueError):
        training.concat_recordings([a, b])


def tally(ground, ground_red, obstacles, missed):
    """A LabelTally with these counts in the 0-2 m band (every other band empty)."""
    t = LabelTally()
    for key, value in (('ground', ground), ('ground_red', ground_red), ('obstacle', obstacles),
                       ('obstacle_green', missed)):
        t.counts[key][0] = value
    t.clouds = 1
    return t


def test_world_rows_take_the_median_world_not_the_pooled_rate():
    # one world with many missed obstacle points dominates the pooled rate, not the median
    worlds = {200: {0.5: tally(100, 1, 1000, 900)}, 201: {0.5: tally(100, 2, 10, 1)},
              202: {0.5: tally(100, 3, 10, 2)}}
    row = training.world_rows(worlds, (0.5,))[0]
    assert row['missed_median_world'] == pytest.approx(0.2)
    assert row['missed_worst_world'] == pytest.approx(0.9)
    assert row['false_red_median_world'] == pytest.approx(0.02)
    assert row['false_red_worst_world'] == pytest.approx(0.03)
    assert row['per_world']['200'] == [pytest.approx(0.01), pytest.approx(0.9)]


def test_median_world_threshold_furthest_inside_both_goals():
    rows = [{'threshold': t, 'false_red_median_world': fr, 'missed_median_world': mi}
            for t, fr, mi in ((0.7, 0.004, 0.045), (0.5, 0.010, 0.02), (0.3, 0.018, 0.01))]
    # margins: min(0.8, 0.1) = 0.1, min(0.5, 0.6) = 0.5, min(0.1, 0.8) = 0.1
    assert training.median_world_threshold(rows, 0.02, 0.05)['threshold'] == 0.5
    # missed over its goal everywhere: the row least far outside (margins -1.9, -1.4, -1.2)
    rows = [dict(r, missed_median_world=r['missed_median_world'] + 0.1) for r in rows]
    assert training.median_world_threshold(rows, 0.02, 0.05)['threshold'] == 0.3


def test_world_rows_leave_out_a_world_without_obstacles_near_the_robot():
    worlds = {200: {0.5: tally(100, 1, 0, 0)}, 201: {0.5: tally(100, 1, 10, 1)}}
    row = training.world_rows(worlds, (0.5,))[0]
    assert row['missed_median_world'] == pytest.approx(0.1)
    assert row['per_world']['200'][1] is None
