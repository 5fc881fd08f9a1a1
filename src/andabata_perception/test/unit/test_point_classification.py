"""Cloud conversion and point classification of the classifier node's core."""
import numpy as np
import pytest
from std_msgs.msg import Header
from sensor_msgs.msg import PointCloud2, PointField

from andabata_msgs.msg import PointLabel
from andabata_perception.cloud_arrays import CloudLayoutError, array_to_cloud, cloud_to_array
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


def test_cloud_round_trip():
    a, _ = feature_cloud_array()
    cloud = array_to_cloud(a, Header(frame_id='odom'))
    assert cloud.width == a.shape[0] and cloud.point_step == a.dtype.itemsize
    back = cloud_to_array(cloud, required=['x', 'valid'])
    for name in a.dtype.names:
        assert (back[name] == a[name]).all()


def test_cloud_with_padding_and_missing_fields():
    # A cloud as the C++ node writes it: valid after label, point_step padded to 4 bytes.
    cloud = PointCloud2(height=1, width=2, point_step=20, row_step=40, is_bigendian=False)
    cloud.fields = [PointField('x', 0, PointField.FLOAT32, 1), PointField('y', 4, PointField.FLOAT32, 1),
                    PointField('z', 8, PointField.FLOAT32, 1), PointField('label', 12, PointField.UINT32, 1),
                    PointField('valid', 16, PointField.UINT8, 1)]
    raw = np.zeros(2, dtype={'names': ['x', 'y', 'z', 'label', 'valid'],
                             'formats': [np.float32] * 3 + [np.uint32, np.uint8],
                             'offsets': [0, 4, 8, 12, 16], 'itemsize': 20})
    raw['x'] = [1.5, -2.0]
    raw['valid'] = [1, 0]
    cloud.data = raw.tobytes()
    a = cloud_to_array(cloud, required=['x', 'valid'])
    assert list(a['x']) == [1.5, -2.0] and list(a['valid']) == [1, 0]
    with pytest.raises(CloudLayoutError, match='normal_verticality'):
        cloud_to_array(cloud, required=['normal_verticality'])
    cloud.data = cloud.data[:30]
    with pytest.raises(CloudLayoutError, match='shorter'):
        cloud_to_array(cloud)
    cloud.fields.append(PointField('x', 0, PointField.FLOAT32, 1))
    with pytest.raises(CloudLayoutError, match='duplicate'):
        cloud_to_array(cloud)


def test_valid_points_classified_indefinite_kept(forest):
    a, truth = feature_cloud_array()
    out = classify_points(a, forest)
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
    out = classify_points(a, forest)
    assert out['label'][3] == PointLabel.INDEFINITE


def test_empty_cloud_gives_empty_output(forest):
    a, _ = feature_cloud_array(0)
    out = classify_points(a, forest)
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
