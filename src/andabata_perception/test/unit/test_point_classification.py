"""Point classification of the classifier node's core (the cloud converter: andabata_msgs)."""
import numpy as np
import pytest
from std_msgs.msg import Header

from andabata_msgs.msg import PointLabel
from andabata_msgs.cloud_arrays import CloudLayoutError, array_to_cloud
from andabata_perception.point_classification import classify_points
from andabata_perception.traversability_forest import TraversabilityForest

from test_traversability_forest import NAMES, PARAMS, synthetic


def feature_cloud_array(n=500, seed=3):
    x, y = synthetic(n, seed)
    dtype = [('x', np.float32), ('y', np.float32), ('z', np.float32)] + [(n_, np.float32) for n_ in NAMES] + \
        [('label', np.uint32), ('valid', np.uint8)]
    a = np.zeros(n, dtype=dtype)
    a['x'] = np.arange(n)
    for i, name in enumerate(NAMES):
        a[name] = x[:, i]
    a['label'] = y
    a['valid'] = 1
    a['valid'][::10] = 0
    return a, y


@pytest.fixture(scope='module')
def forest():
    x, y = synthetic()
    return TraversabilityForest.fit(x, y, NAMES, PARAMS)


def test_valid_points_classified_indefinite_kept(forest):
    a, truth = feature_cloud_array()
    out, nonfinite = classify_points(a, forest)
    assert nonfinite == 0
    assert out.dtype.names == ('x', 'y', 'z', 'label')
    assert out.shape == a.shape
    assert (out['x'] == a['x']).all()
    invalid = a['valid'] == 0
    assert (out['label'][invalid] == PointLabel.INDEFINITE).all()
    valid_labels = out['label'][~invalid]
    assert set(np.unique(valid_labels)) <= {PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE}
    assert (valid_labels == truth[~invalid]).mean() > 0.95


def test_non_finite_features_are_indefinite(forest):
    a, _ = feature_cloud_array(20)
    a[NAMES[0]][3] = np.nan
    out, nonfinite = classify_points(a, forest)
    assert out['label'][3] == PointLabel.INDEFINITE
    assert nonfinite == (1 if a['valid'][3] else 0)


def test_empty_cloud_gives_empty_output(forest):
    a, _ = feature_cloud_array(0)
    out, nonfinite = classify_points(a, forest)
    assert out.shape == (0,)
    cloud = array_to_cloud(out, Header())
    assert cloud.width == 0 and [f.name for f in cloud.fields] == ['x', 'y', 'z', 'label']


def test_wrong_layout_is_an_error(forest):
    a, _ = feature_cloud_array(10)
    no_feature = a[[n for n in a.dtype.names if n != NAMES[1]]]
    with pytest.raises(CloudLayoutError, match=NAMES[1]):
        classify_points(no_feature, forest)
    wrong_type = a.astype([(n, np.float64 if n == NAMES[0] else a.dtype[n]) for n in a.dtype.names])
    with pytest.raises(CloudLayoutError, match='float32'):
        classify_points(wrong_type, forest)
