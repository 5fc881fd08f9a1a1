"""sensor_msgs/PointCloud2 <-> numpy structured arrays: the one converter of every Python package.

Message classes only (no rospy). Fields are read by name at their offsets in the cloud's byte
order; arrays come back in native byte order.
"""
import numpy as np
from sensor_msgs.msg import PointCloud2, PointField

_NUMPY_OF_FIELD = {
    PointField.INT8: np.int8, PointField.UINT8: np.uint8,
    PointField.INT16: np.int16, PointField.UINT16: np.uint16,
    PointField.INT32: np.int32, PointField.UINT32: np.uint32,
    PointField.FLOAT32: np.float32, PointField.FLOAT64: np.float64,
}
_FIELD_OF_NUMPY = {np.dtype(v): k for k, v in _NUMPY_OF_FIELD.items()}

# The classified-cloud contract (points/classified): what the classifier writes and the
# navigation and the mission recorder read.
CLASSIFIED = np.dtype([('x', np.float32), ('y', np.float32), ('z', np.float32),
                       ('label', np.uint32)])


class CloudLayoutError(ValueError):
    """The cloud's fields or data do not have the layout the caller needs."""


def _missing(names, have):
    missing = [n for n in names if n not in have]
    if missing:
        raise CloudLayoutError('cloud has no field %s (fields: %s)'
                               % (', '.join(repr(n) for n in missing), ', '.join(have) or 'none'))


def cloud_dtype(cloud, names=None):
    """numpy dtype of one point of `cloud` in its byte order (itemsize = point_step).

    `names`: the fields to read (every field when None); the others may have any layout."""
    fields = list(cloud.fields)
    if names is not None:
        _missing(names, [f.name for f in fields])
        fields = [f for f in fields if f.name in names]
    order = '>' if cloud.is_bigendian else '<'
    formats = []
    for f in fields:
        if f.datatype not in _NUMPY_OF_FIELD:
            raise CloudLayoutError('field %r has unknown datatype %d' % (f.name, f.datatype))
        if f.count != 1:
            raise CloudLayoutError('field %r has count %d, expected 1' % (f.name, f.count))
        formats.append(np.dtype(_NUMPY_OF_FIELD[f.datatype]).newbyteorder(order))
    names = [f.name for f in fields]
    if len(set(names)) != len(names):
        raise CloudLayoutError('duplicate field names: %s' % names)
    try:
        return np.dtype({'names': names, 'formats': formats,
                         'offsets': [f.offset for f in fields], 'itemsize': cloud.point_step})
    except ValueError as e:
        raise CloudLayoutError('fields do not fit in point_step %d: %s' % (cloud.point_step, e))


def cloud_to_array(cloud, required=(), only=False):
    """Structured array of the points of `cloud`; every name in `required` must be a field.

    With `only`, just the `required` fields are read (the others may have any layout)."""
    dtype = cloud_dtype(cloud, list(required) if only else None)
    _missing(required, dtype.names)
    n = cloud.width * cloud.height
    if n == 0:
        return np.zeros(0, dtype=dtype.newbyteorder('='))
    if cloud.row_step < cloud.width * cloud.point_step or len(cloud.data) < cloud.row_step * cloud.height:
        raise CloudLayoutError('data (%d bytes) shorter than %d rows of %d points of %d bytes'
                               % (len(cloud.data), cloud.height, cloud.width, cloud.point_step))
    buf = np.frombuffer(bytes(cloud.data) if not isinstance(cloud.data, bytes) else cloud.data,
                        dtype=np.uint8)
    rows = buf[:cloud.row_step * cloud.height].reshape(cloud.height, cloud.row_step)
    rows = rows[:, :cloud.width * cloud.point_step]
    points = np.ascontiguousarray(rows).view(dtype).reshape(-1)
    return points.astype(dtype.newbyteorder('=')) if cloud.is_bigendian else points


def check_fields(points, names=(), types=None):
    """Raises CloudLayoutError naming the fields of `names` and `types` (name -> numpy type)
    that the structured array `points` lacks, or the first it holds with another type."""
    types = types or {}
    _missing(list(names) + [n for n in types if n not in names], points.dtype.names or ())
    for name, t in types.items():
        if points.dtype[name] != t:
            raise CloudLayoutError('field %r is %s, expected %s'
                                   % (name, points.dtype[name], np.dtype(t)))


def array_to_cloud(array, header):
    """Dense unorganised little-endian PointCloud2 of a structured array (fields packed in dtype
    order)."""
    packed = np.empty(array.shape[0], dtype=[(name, array.dtype[name].newbyteorder('<'))
                                             for name in array.dtype.names])
    for name in array.dtype.names:
        packed[name] = array[name]
    cloud = PointCloud2()
    cloud.header = header
    cloud.height = 1
    cloud.width = packed.shape[0]
    cloud.fields = [PointField(name=name, offset=packed.dtype.fields[name][1],
                               datatype=_FIELD_OF_NUMPY[packed.dtype[name].newbyteorder('=')],
                               count=1)
                    for name in packed.dtype.names]
    cloud.is_bigendian = False
    cloud.point_step = packed.dtype.itemsize
    cloud.row_step = cloud.point_step * cloud.width
    cloud.is_dense = True
    cloud.data = packed.tobytes()
    return cloud


def classified_points(cloud):
    """(points (N, 3) float64, labels (N,) uint32) of a classified cloud (CLASSIFIED's fields and
    types; other fields are ignored). Raises CloudLayoutError naming what is wrong."""
    points = cloud_to_array(cloud, CLASSIFIED.names, only=True)
    check_fields(points, types={name: CLASSIFIED[name] for name in CLASSIFIED.names})
    xyz = np.empty((len(points), 3), dtype=np.float64)
    for i, axis in enumerate('xyz'):
        xyz[:, i] = points[axis]
    return xyz, points['label'].astype(np.uint32)


def classified_cloud(points, labels, header):
    """PointCloud2 in CLASSIFIED's layout of (N, 3) points and N labels."""
    points = np.asarray(points)
    array = np.empty(len(points), dtype=CLASSIFIED)
    for i, axis in enumerate('xyz'):
        array[axis] = points[:, i]
    array['label'] = labels
    return array_to_cloud(array, header)
