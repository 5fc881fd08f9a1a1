import numpy as np
import pytest
from sensor_msgs.msg import PointCloud2, PointField

from andabata_navigation.cloud import (CloudError, classified_points, make_classified_fields,
                                       pack_classified)


def cloud(points, labels, fields=None, point_step=16):
    pts = np.asarray(points, dtype=float)
    return PointCloud2(height=1, width=len(pts), fields=fields or make_classified_fields(),
                       is_bigendian=False, point_step=point_step, row_step=point_step * len(pts),
                       data=pack_classified(pts, labels), is_dense=False)


def test_round_trip():
    pts = np.array([[1.0, 2.0, 3.0], [np.nan, 0.5, -1.0]])
    p, lab = classified_points(cloud(pts, [1, 2]))
    assert np.allclose(p[0], pts[0]) and np.isnan(p[1, 0])
    assert list(lab) == [1, 2]


def test_fields_in_another_order_are_read_by_offset():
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


def test_wrong_layout_raises_clear_errors():
    c = cloud([[0, 0, 0]], [1])
    c.fields = c.fields[:3]
    with pytest.raises(CloudError, match="no field 'label'"):
        classified_points(c)
    c = cloud([[0, 0, 0]], [1])
    c.fields[3].datatype = PointField.FLOAT32
    with pytest.raises(CloudError, match="'label' has datatype"):
        classified_points(c)
    c = cloud([[0, 0, 0], [1, 1, 1]], [1, 1])
    c.data = c.data[:20]
    with pytest.raises(CloudError, match='bytes'):
        classified_points(c)
