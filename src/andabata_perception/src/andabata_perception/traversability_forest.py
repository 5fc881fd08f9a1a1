"""The random forest that labels points traversable / nontraversable, and its model file.

The model file is gzip'd: a pickled header dict (the names of the features the forest expects
= cloud field names in column order, its hyper-parameters, the scikit-learn version that wrote
it), then the pickled forest. A pickled forest is only safe to load with the scikit-learn minor
version that wrote it (Debian 12 has 1.2, Debian 13 1.4), so `load` retrains the forest from
the committed training data, with the recorded hyper-parameters and a fixed random_state,
whenever the versions differ (~30 s), and keeps the refit forest in `cache_dir` when given,
keyed by both files and the installed version, so the next start loads it instead.
"""
import gzip
import hashlib
import os
import pickle

import numpy as np
import sklearn
from sklearn.ensemble import RandomForestClassifier

from andabata_msgs.msg import PointLabel

MODEL_FORMAT = 1
REBUILD_HINT = ('rebuild it from the committed training data with `rosrun andabata_training '
                'train_model.py fit` (= `.venv/bin/python3 src/andabata_training/scripts/train_model.py fit` '
                'in the workspace), or from the simulator with `make model`')


class ModelError(RuntimeError):
    """The model file is missing, unreadable or inconsistent."""


def _cache_path(cache_dir, model_path, data_path):
    """Where the refit of this model on this data with this scikit-learn is kept, or None."""
    if not cache_dir:
        return None
    key = hashlib.sha256(sklearn.__version__.encode())
    for p in (model_path, data_path):
        with open(p, 'rb') as f:
            key.update(hashlib.sha256(f.read()).digest())
    return os.path.join(cache_dir, 'traversability_forest-%s.pkl.gz' % key.hexdigest()[:16])


def _minor_version(version):
    return tuple(version.split('.')[:2])


def train_forest(features, labels, n_estimators, max_depth, min_samples_leaf=1, random_state=0, n_jobs=1):
    """A forest fitted to features (N x F) and PointLabel labels (TRAVERSABLE / NONTRAVERSABLE)."""
    forest = RandomForestClassifier(n_estimators=n_estimators, max_depth=max_depth,
                                    min_samples_leaf=min_samples_leaf, random_state=random_state,
                                    n_jobs=n_jobs)
    forest.fit(np.asarray(features, dtype=np.float32), np.asarray(labels))
    return forest


def load_training_data(path):
    """(features N x F float32, labels N, feature names) from a committed training npz."""
    with np.load(path, allow_pickle=False) as data:
        return (data['features'].astype(np.float32), data['labels'].astype(np.int64),
                [str(n) for n in data['feature_names']])


class TraversabilityForest(object):
    """A fitted forest plus the feature names (cloud fields) it reads, in column order."""

    def __init__(self, forest, feature_names, params, trained_here=False, threshold=0.5):
        self.forest = forest
        self.feature_names = list(feature_names)
        self.params = dict(params)
        self.trained_here = trained_here
        # A point is nontraversable when at least this share of the trees' votes says so
        # (0.5: the majority, scikit-learn's predict); chosen on the validation seeds.
        if not 0.0 < threshold < 1.0:
            raise ModelError('nontraversable threshold %r outside (0, 1)' % (threshold,))
        self.threshold = float(threshold)
        classes = set(int(c) for c in forest.classes_)
        if not classes <= {PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE}:
            raise ModelError('forest predicts classes %s, expected PointLabel TRAVERSABLE/NONTRAVERSABLE'
                             % sorted(classes))

    @classmethod
    def fit(cls, features, labels, feature_names, params, threshold=0.5):
        forest = train_forest(features, labels, **params)
        return cls(forest, feature_names, params, trained_here=True, threshold=threshold)

    def save(self, path):
        # Two pickles in one file: the plain header first, so that `load` can check the
        # scikit-learn version before it unpickles the forest (which may fail across versions).
        header = {'format': MODEL_FORMAT, 'sklearn_version': sklearn.__version__,
                  'feature_names': self.feature_names, 'params': self.params,
                  'nontraversable_threshold': self.threshold}
        tmp = '%s.%d.tmp' % (path, os.getpid())  # two nodes may write the same cache file
        with gzip.open(tmp, 'wb', compresslevel=6) as f:
            pickle.dump(header, f, protocol=4)
            pickle.dump(self.forest, f, protocol=4)
        os.replace(tmp, path)

    @classmethod
    def load(cls, path, training_data_path=None, log=None, cache_dir=None):
        """Loads `path`; retrains from `training_data_path` when scikit-learn's version differs
        (or loads that refit from `cache_dir`, and stores it there).

        Raises ModelError naming the file and the rebuild command when it cannot."""
        if not os.path.isfile(path):
            raise ModelError('model file %s not found; %s' % (path, REBUILD_HINT))
        try:
            with gzip.open(path, 'rb') as f:
                header = pickle.load(f)
                if not isinstance(header, dict) or header.get('format') != MODEL_FORMAT:
                    raise ModelError('model file %s is not an andabata_perception model (format %d); %s'
                                     % (path, MODEL_FORMAT, REBUILD_HINT))
                same_version = _minor_version(header['sklearn_version']) == _minor_version(sklearn.__version__)
                forest = pickle.load(f) if same_version else None
        except ModelError:
            raise
        except Exception as e:  # a corrupt or foreign file can fail in many ways
            raise ModelError('model file %s is unreadable (%s: %s); %s'
                             % (path, type(e).__name__, e, REBUILD_HINT))
        names, params = header['feature_names'], header['params']
        threshold = header.get('nontraversable_threshold', 0.5)  # older files: the majority
        if same_version:
            if not isinstance(forest, RandomForestClassifier):
                raise ModelError('model file %s holds a %s, not a random forest; %s'
                                 % (path, type(forest).__name__, REBUILD_HINT))
            return cls(forest, names, params, threshold=threshold)
        # Different scikit-learn: refit on the committed data, same hyper-parameters and seed.
        if training_data_path is None or not os.path.isfile(training_data_path):
            raise ModelError('model file %s was written by scikit-learn %s (installed: %s) and the training '
                             'data %s to refit it is missing; %s'
                             % (path, header['sklearn_version'], sklearn.__version__, training_data_path,
                                REBUILD_HINT))
        features, labels, data_names = load_training_data(training_data_path)
        if data_names != names:
            raise ModelError('training data %s has features %s, model %s expects %s; %s'
                             % (training_data_path, data_names, path, names, REBUILD_HINT))
        cached = _cache_path(cache_dir, path, training_data_path)
        if cached and os.path.isfile(cached):
            try:
                forest = cls.load(cached)
                if (forest.feature_names == names and forest.params == params
                        and forest.threshold == threshold):
                    if log:
                        log('model %s was written by scikit-learn %s: using its refit %s'
                            % (path, header['sklearn_version'], cached))
                    return forest
            except ModelError:
                pass  # a broken cache is refitted over
        if log:
            log('model %s was written by scikit-learn %s, installed is %s: refitting on %d points of %s'
                % (path, header['sklearn_version'], sklearn.__version__, len(labels), training_data_path))
        forest = cls.fit(features, labels, names, params, threshold)
        if cached:
            try:
                os.makedirs(cache_dir, exist_ok=True)
                forest.save(cached)
            except OSError as e:
                if log:
                    log('cannot keep the refit forest in %s: %s' % (cached, e))
        return forest

    def predict(self, features):
        """PointLabel (uint32) for every row of features (N x F)."""
        features = np.asarray(features, dtype=np.float32)
        if features.ndim != 2 or features.shape[1] != len(self.feature_names):
            raise ValueError('expected N x %d features (%s), got shape %s'
                             % (len(self.feature_names), self.feature_names, features.shape))
        if features.shape[0] == 0:
            return np.zeros(0, dtype=np.uint32)
        if self.threshold == 0.5:
            return self.forest.predict(features).astype(np.uint32)
        return self.nontraversable_share_to_labels(self.nontraversable_share(features), self.threshold)

    def nontraversable_share(self, features):
        """The trees' mean probability of NONTRAVERSABLE for every row of features (N x F)."""
        proba = self.forest.predict_proba(np.asarray(features, dtype=np.float32))
        cls = list(int(c) for c in self.forest.classes_)
        if PointLabel.NONTRAVERSABLE not in cls:
            return np.zeros(proba.shape[0])
        return proba[:, cls.index(PointLabel.NONTRAVERSABLE)]

    @staticmethod
    def nontraversable_share_to_labels(share, threshold):
        return np.where(share >= threshold, PointLabel.NONTRAVERSABLE,
                        PointLabel.TRAVERSABLE).astype(np.uint32)
