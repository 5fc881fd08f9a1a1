"""Classified PointCloud2 -> numpy arrays, by the cloud's own field list (no loop over points).

Only the generated sensor_msgs classes are used (no rospy): any object with the PointCloud2
attributes works.
"""
import numpy as np
from sensor_msgs.msg import PointField

_NUMPY = {PointField.INT8: 'i1', PointField.UINT8: 'u1', PointField.INT16: 'i2',
          PointField.UINT16: 'u2', PointField.INT32: 'i4', PointField.UINT32: 'u4',
          PointField.FLOAT32: 'f4', PointField.FLOAT64: 'f8'}
_NEEDED = {'x': PointField.FLOAT32, 'y': PointField.FLOAT32, 'z': PointField.FLOAT32,
           'label': PointField.UINT32}


class CloudError(ValueError):
    """The cloud's layout is not the classified-cloud contract; the message says why."""


def classified_points(cloud):
    """(points (N, 3) float64, labels (N,) uint32) of a classified cloud.

    Raises CloudError when a field is missing, of the wrong type, or the buffer is short."""
    fields = {f.name: f for f in cloud.fields}
    for name, datatype in _NEEDED.items():
        f = fields.get(name)
        if f is None:
            raise CloudError('cloud has no field %r (fields: %s)'
                             % (name, ', '.join(fields) or 'none'))
        if f.datatype != datatype or f.count != 1:
            raise CloudError('field %r has datatype %d count %d, expected %s count 1'
                             % (name, f.datatype, f.count, _NUMPY[datatype]))
        if f.offset + np.dtype(_NUMPY[datatype]).itemsize > cloud.point_step:
            raise CloudError('field %r at offset %d does not fit point_step %d'
                             % (name, f.offset, cloud.point_step))
    n = cloud.width * cloud.height
    if cloud.height > 1 and cloud.row_step != cloud.width * cloud.point_step:
        raise CloudError('padded rows (row_step %d != width %d * point_step %d) unsupported'
                         % (cloud.row_step, cloud.width, cloud.point_step))
    if len(cloud.data) < n * cloud.point_step:
        raise CloudError('data has %d bytes, %d points of %d bytes need %d'
                         % (len(cloud.data), n, cloud.point_step, n * cloud.point_step))
    order = '>' if cloud.is_bigendian else '<'
    dtype = np.dtype({'names': list(_NEEDED),
                      'formats': [order + _NUMPY[t] for t in _NEEDED.values()],
                      'offsets': [fields[name].offset for name in _NEEDED],
                      'itemsize': cloud.point_step})
    arr = np.frombuffer(cloud.data, dtype=dtype, count=n)
    points = np.empty((n, 3), dtype=np.float64)
    points[:, 0] = arr['x']
    points[:, 1] = arr['y']
    points[:, 2] = arr['z']
    return points, arr['label'].astype(np.uint32)


def make_classified_fields():
    """The PointField list of the contract: x, y, z FLOAT32, label UINT32 (16-byte points)."""
    return [PointField(name=n, offset=4 * i, datatype=t, count=1)
            for i, (n, t) in enumerate(_NEEDED.items())]


def pack_classified(points, labels):
    """Bytes of an x, y, z, label cloud in make_classified_fields() layout (little endian)."""
    points = np.asarray(points, dtype=np.float32)
    rec = np.empty(len(points), dtype=[('x', '<f4'), ('y', '<f4'), ('z', '<f4'), ('label', '<u4')])
    rec['x'], rec['y'], rec['z'] = points[:, 0], points[:, 1], points[:, 2]
    rec['label'] = labels
    return rec.tobytes()
