"""The PointCloud2 <-> numpy converter: round trip, layouts, byte order, clear errors."""
import numpy as np
import pytest
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

from andabata_msgs.cloud_arrays import (CLASSIFIED, CloudLayoutError, array_to_cloud,
                                        check_fields, classified_cloud, classified_points,
                                        cloud_to_array)


def feature_array(n=50):
    a = np.zeros(n, dtype=[('x', np.float32), ('y', np.float32), ('z', np.float32),
                           ('slope', np.float64), ('label', np.uint32), ('valid', np.uint8)])
    a['x'] = np.arange(n)
    a['y'] = -a['x']
    a['slope'] = np.linspace(0.0, 1.0, n)
    a['label'] = np.arange(n) % 4
    a['valid'][::3] = 1
    return a


def test_round_trip():
    a = feature_array()
    cloud = array_to_cloud(a, Header(frame_id='odom'))
    assert cloud.width == a.shape[0] and cloud.point_step == a.dtype.itemsize
    assert not cloud.is_bigendian
    back = cloud_to_array(cloud, required=['x', 'valid'])
    for name in a.dtype.names:
        assert (back[name] == a[name]).all()


def test_padding_and_missing_fields_named():
    # A cloud as the C++ nodes write it: valid after label, point_step padded to 4 bytes.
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
    with pytest.raises(CloudLayoutError, match="no field 'normal_verticality'"):
        cloud_to_array(cloud, required=['normal_verticality'])
    cloud.data = cloud.data[:30]
    with pytest.raises(CloudLayoutError, match='shorter'):
        cloud_to_array(cloud)
    cloud.fields.append(PointField('x', 0, PointField.FLOAT32, 1))
    with pytest.raises(CloudLayoutError, match='duplicate'):
        cloud_to_array(cloud)


def test_padded_rows_of_an_organised_cloud():
    a = feature_array(6)
    flat = array_to_cloud(a, Header())
    step = flat.point_step
    rows = [flat.data[r * 3 * step:(r + 1) * 3 * step] + b'\0' * 8 for r in range(2)]
    cloud = PointCloud2(height=2, width=3, fields=flat.fields, point_step=step,
                        row_step=3 * step + 8, data=b''.join(rows))
    assert (cloud_to_array(cloud)['x'] == a['x']).all()


def test_big_endian_cloud_reads_as_the_little_endian_one():
    a = feature_array()
    little = array_to_cloud(a, Header())
    big = array_to_cloud(a.astype(a.dtype.newbyteorder('>')), Header())
    assert big.data == little.data    # the writer is always little-endian
    swapped = np.frombuffer(little.data, dtype=cloud_to_array(little).dtype).astype(
        cloud_to_array(little).dtype.newbyteorder('>'))
    big.data, big.is_bigendian = swapped.tobytes(), True
    assert big.data != little.data
    back = cloud_to_array(big)
    assert back.dtype.isnative and back.dtype['x'] == np.float32
    for name in a.dtype.names:
        assert (back[name] == a[name]).all()
    p, lab = classified_points(big)
    assert (p[:, 1] == a['y']).all() and (lab == a['label']).all()


def test_only_the_required_fields_need_a_known_layout():
    cloud = array_to_cloud(feature_array(), Header())
    cloud.fields[3].count = 3
    with pytest.raises(CloudLayoutError, match="'slope' has count 3"):
        cloud_to_array(cloud)
    assert cloud_to_array(cloud, ['x', 'label'], only=True).dtype.names == ('x', 'label')
    cloud.fields[3].datatype = 42
    with pytest.raises(CloudLayoutError, match="'slope' has unknown datatype 42"):
        cloud_to_array(cloud)
    cloud.fields[0].offset = cloud.point_step - 2
    with pytest.raises(CloudLayoutError, match='point_step'):
        cloud_to_array(cloud, ['x'], only=True)


def test_classified_round_trip():
    pts = np.array([[1.0, 2.0, 3.0], [np.nan, 0.5, -1.0]])
    cloud = classified_cloud(pts, [1, 2], Header(frame_id='odom'))
    assert [f.name for f in cloud.fields] == list(CLASSIFIED.names) and cloud.point_step == 16
    p, lab = classified_points(cloud)
    assert p.dtype == np.float64 and lab.dtype == np.uint32
    assert np.allclose(p[0], pts[0]) and np.isnan(p[1, 0])
    assert list(lab) == [1, 2]
    assert classified_points(classified_cloud(np.zeros((0, 3)), [], Header()))[0].shape == (0, 3)


def test_classified_fields_in_another_order_are_read_by_offset():
    rec = np.zeros(2, dtype=[('label', '<u4'), ('pad', '<f4'), ('x', '<f4'), ('y', '<f4'),
                             ('z', '<f4')])
    rec['x'], rec['y'], rec['z'], rec['label'] = [1, 2], [3, 4], [5, 6], [3, 1]
    fields = [PointField('label', 0, PointField.UINT32, 1),
              PointField('x', 8, PointField.FLOAT32, 1),
              PointField('y', 12, PointField.FLOAT32, 1),
              PointField('z', 16, PointField.FLOAT32, 1)]
    msg = PointCloud2(height=1, width=2, fields=fields, point_step=20, row_step=40,
                      data=rec.tobytes())
    p, lab = classified_points(msg)
    assert p.tolist() == [[1, 3, 5], [2, 4, 6]] and list(lab) == [3, 1]


def test_classified_wrong_layout_named():
    c = classified_cloud([[0, 0, 0]], [1], Header())
    c.fields = c.fields[:3]
    with pytest.raises(CloudLayoutError, match="cloud has no field 'label' \\(fields: x, y, z\\)"):
        classified_points(c)
    c = classified_cloud([[0, 0, 0]], [1], Header())
    c.fields[3].datatype = PointField.FLOAT32
    with pytest.raises(CloudLayoutError, match="'label' is float32, expected uint32"):
        classified_points(c)
    c = classified_cloud([[0, 0, 0], [1, 1, 1]], [1, 1], Header())
    c.data = c.data[:20]
    with pytest.raises(CloudLayoutError, match='bytes'):
        classified_points(c)


def test_check_fields_names_the_field():
    a = np.zeros(2, dtype=[('x', np.float64), ('valid', np.uint8)])
    with pytest.raises(CloudLayoutError, match="'x' is float64, expected float32"):
        check_fields(a, ['valid'], {'x': np.float32})
    with pytest.raises(CloudLayoutError, match="no field 'label', 'z'"):
        check_fields(a, ['valid', 'label'], {'z': np.float32})
    check_fields(a, ['valid'], {'valid': np.uint8})
