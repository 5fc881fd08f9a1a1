"""The forest wrapper: fitting, saving, loading, refitting on a version change, bad files."""
import gzip
import os
import pickle

import numpy as np
import pytest

from andabata_msgs.msg import PointLabel
from andabata_perception import traversability_forest as tf_mod
from andabata_perception.traversability_forest import ModelError, TraversabilityForest

NAMES = ['normal_verticality', 'height_range', 'relative_height']
PARAMS = {'n_estimators': 5, 'max_depth': 6, 'min_samples_leaf': 2, 'random_state': 0}


def synthetic(n=2000, seed=0):
    """Ground: vertical normal, small height range; obstacles: the opposite."""
    rng = np.random.default_rng(seed)
    y = rng.choice([PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE], n)
    ground = y == PointLabel.TRAVERSABLE
    x = np.empty((n, 3), np.float32)
    x[:, 0] = np.where(ground, rng.uniform(0.9, 1.0, n), rng.uniform(0.0, 0.6, n))
    x[:, 1] = np.where(ground, rng.uniform(0.0, 0.05, n), rng.uniform(0.1, 0.5, n))
    x[:, 2] = rng.uniform(0, 1, n)
    return x, y


def write_data(path, x, y, names=NAMES):
    np.savez_compressed(path, features=x, labels=y.astype(np.uint8), feature_names=np.array(names))


def test_fit_predicts_both_classes():
    x, y = synthetic()
    forest = TraversabilityForest.fit(x, y, NAMES, PARAMS)
    xt, yt = synthetic(seed=1)
    pred = forest.predict(xt)
    assert pred.dtype == np.uint32
    assert (pred == yt).mean() > 0.95
    assert forest.predict(np.zeros((0, 3), np.float32)).shape == (0,)
    with pytest.raises(ValueError):
        forest.predict(np.zeros((4, 2), np.float32))


def test_save_and_load_round_trip(tmp_path):
    x, y = synthetic()
    forest = TraversabilityForest.fit(x, y, NAMES, PARAMS)
    path = str(tmp_path / 'model.pkl.gz')
    forest.save(path)
    loaded = TraversabilityForest.load(path)
    assert loaded.feature_names == NAMES
    assert not loaded.trained_here
    assert (loaded.predict(x) == forest.predict(x)).all()


def test_missing_model_names_file_and_command(tmp_path):
    path = str(tmp_path / 'nope.pkl.gz')
    with pytest.raises(ModelError) as e:
        TraversabilityForest.load(path)
    assert path in str(e.value) and 'train_model' in str(e.value)


def test_corrupt_model_names_file_and_command(tmp_path):
    path = tmp_path / 'bad.pkl.gz'
    path.write_bytes(b'this is not a model')
    with pytest.raises(ModelError) as e:
        TraversabilityForest.load(str(path))
    assert str(path) in str(e.value) and 'make model' in str(e.value)
    with gzip.open(str(path), 'wb') as f:
        pickle.dump({'something': 'else'}, f)
    with pytest.raises(ModelError):
        TraversabilityForest.load(str(path))
    # A valid header followed by a truncated forest.
    x, y = synthetic(200)
    TraversabilityForest.fit(x, y, NAMES, PARAMS).save(str(path))
    with gzip.open(str(path), 'rb') as f:
        raw = f.read()
    with gzip.open(str(path), 'wb') as f:
        f.write(raw[:len(raw) // 2])
    with pytest.raises(ModelError) as e:
        TraversabilityForest.load(str(path))
    assert 'unreadable' in str(e.value)


def test_other_sklearn_version_refits_from_training_data(tmp_path, monkeypatch):
    x, y = synthetic()
    data = str(tmp_path / 'data.npz')
    write_data(data, x, y)
    path = str(tmp_path / 'model.pkl.gz')
    TraversabilityForest.fit(x, y, NAMES, PARAMS).save(path)
    # A forest another scikit-learn pickled may not even unpickle here: it must not be touched.
    with gzip.open(path, 'rb') as f:
        header = pickle.load(f)
    with gzip.open(path, 'wb') as f:
        pickle.dump(header, f, protocol=4)
        f.write(b'not a forest this version can read')
    # Pretend the model came from another scikit-learn (as a Debian 12 model on Debian 13).
    monkeypatch.setattr(tf_mod.sklearn, '__version__', '0.99.0')
    messages = []
    refit = TraversabilityForest.load(path, data, log=messages.append)
    assert refit.trained_here and messages and '0.99' in messages[0]
    assert refit.params == PARAMS
    xt, yt = synthetic(seed=2)
    assert (refit.predict(xt) == yt).mean() > 0.95
    # Same seed, same data: the refit is deterministic.
    again = TraversabilityForest.load(path, data)
    assert (again.predict(xt) == refit.predict(xt)).all()
    # Without the training data it refuses, naming what is missing.
    with pytest.raises(ModelError) as e:
        TraversabilityForest.load(path, str(tmp_path / 'missing.npz'))
    assert 'missing.npz' in str(e.value)
    # Training data with other features than the model's is refused too.
    write_data(data, x, y, names=['a', 'b', 'c'])
    with pytest.raises(ModelError):
        TraversabilityForest.load(path, data)


def test_a_refit_is_kept_in_the_cache_and_loaded_from_it(tmp_path, monkeypatch):
    x, y = synthetic()
    data = str(tmp_path / 'data.npz')
    write_data(data, x, y)
    path = str(tmp_path / 'model.pkl.gz')
    TraversabilityForest.fit(x, y, NAMES, PARAMS).save(path)
    monkeypatch.setattr(tf_mod.sklearn, '__version__', '0.99.0')
    cache = str(tmp_path / 'cache')
    messages = []
    refit = TraversabilityForest.load(path, data, log=messages.append, cache_dir=cache)
    assert refit.trained_here and 'refitting' in messages[-1]
    kept = os.listdir(cache)
    assert len(kept) == 1
    cached = TraversabilityForest.load(path, data, log=messages.append, cache_dir=cache)
    assert not cached.trained_here and 'using its refit' in messages[-1]
    xt, _ = synthetic(seed=2)
    assert (cached.predict(xt) == refit.predict(xt)).all()
    # Another scikit-learn (or other data) does not take it; a broken cache file is refitted.
    monkeypatch.setattr(tf_mod.sklearn, '__version__', '0.98.0')
    assert TraversabilityForest.load(path, data, cache_dir=cache).trained_here
    assert len(os.listdir(cache)) == 2
    for name in os.listdir(cache):
        with open(os.path.join(cache, name), 'wb') as f:
            f.write(b'garbage')
    assert TraversabilityForest.load(path, data, cache_dir=cache).trained_here


def test_threshold_moves_the_boundary_and_survives_save_load_and_refit(tmp_path):
    x, y = synthetic()
    noisy = y.copy()
    flip = np.random.default_rng(3).random(len(y)) < 0.2   # overlapping classes: shares in between
    noisy[flip] = np.where(y[flip] == PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE,
                           PointLabel.TRAVERSABLE)
    majority = TraversabilityForest.fit(x, noisy, NAMES, PARAMS)
    low = TraversabilityForest.fit(x, noisy, NAMES, PARAMS, threshold=0.2)
    xt, _ = synthetic(seed=1)
    n_major = (majority.predict(xt) == PointLabel.NONTRAVERSABLE).sum()
    n_low = (low.predict(xt) == PointLabel.NONTRAVERSABLE).sum()
    assert n_low > n_major
    share = low.nontraversable_share(xt)
    assert np.array_equal(low.predict(xt), np.where(share >= 0.2, PointLabel.NONTRAVERSABLE,
                                                    PointLabel.TRAVERSABLE))
    path = str(tmp_path / 'm.pkl.gz')
    low.save(path)
    assert TraversabilityForest.load(path).threshold == 0.2
    # Another scikit-learn: the refit keeps the threshold of the header.
    data = str(tmp_path / 'd.npz')
    write_data(data, x, noisy)
    with gzip.open(path, 'rb') as f:
        header = pickle.load(f)
    header['sklearn_version'] = '0.1.0'
    with gzip.open(path, 'wb') as f:
        pickle.dump(header, f)
        pickle.dump(None, f)
    refit = TraversabilityForest.load(path, data)
    assert refit.threshold == 0.2
    assert np.array_equal(refit.predict(xt), low.predict(xt))
    with pytest.raises(ModelError, match='threshold'):
        TraversabilityForest.fit(x, y, NAMES, PARAMS, threshold=1.0)
