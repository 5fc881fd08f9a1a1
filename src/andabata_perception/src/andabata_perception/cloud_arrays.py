"""sensor_msgs/PointCloud2 <-> numpy structured arrays (no rospy: message classes only)."""
import numpy as np
from sensor_msgs.msg import PointCloud2, PointField

_NUMPY_OF_FIELD = {
    PointField.INT8: np.int8, PointField.UINT8: np.uint8,
    PointField.INT16: np.int16, PointField.UINT16: np.uint16,
    PointField.INT32: np.int32, PointField.UINT32: np.uint32,
    PointField.FLOAT32: np.float32, PointField.FLOAT64: np.float64,
}
_FIELD_OF_NUMPY = {np.dtype(v): k for k, v in _NUMPY_OF_FIELD.items()}


class CloudLayoutError(ValueError):
    """The cloud's fields or data do not have the layout the caller needs."""


def cloud_dtype(cloud):
    """numpy dtype of one point of `cloud` (fields at their offsets, itemsize = point_step)."""
    if cloud.is_bigendian:
        raise CloudLayoutError('big-endian clouds are not supported')
    names, formats, offsets = [], [], []
    for f in cloud.fields:
        if f.datatype not in _NUMPY_OF_FIELD:
            raise CloudLayoutError('field %r has unknown datatype %d' % (f.name, f.datatype))
        if f.count != 1:
            raise CloudLayoutError('field %r has count %d, expected 1' % (f.name, f.count))
        names.append(f.name)
        formats.append(_NUMPY_OF_FIELD[f.datatype])
        offsets.append(f.offset)
    if len(set(names)) != len(names):
        raise CloudLayoutError('duplicate field names: %s' % names)
    try:
        return np.dtype({'names': names, 'formats': formats, 'offsets': offsets,
                         'itemsize': cloud.point_step})
    except ValueError as e:
        raise CloudLayoutError('fields do not fit in point_step %d: %s' % (cloud.point_step, e))


def cloud_to_array(cloud, required=()):
    """Structured array of the points of `cloud`; every name in `required` must be a field."""
    dtype = cloud_dtype(cloud)
    missing = [name for name in required if name not in dtype.names]
    if missing:
        raise CloudLayoutError('missing fields %s (cloud has %s)' % (missing, list(dtype.names)))
    n = cloud.width * cloud.height
    if n == 0:
        return np.zeros(0, dtype=dtype)
    if cloud.row_step < cloud.width * cloud.point_step or len(cloud.data) < cloud.row_step * cloud.height:
        raise CloudLayoutError('data (%d bytes) shorter than %d rows of %d points of %d bytes'
                               % (len(cloud.data), cloud.height, cloud.width, cloud.point_step))
    buf = np.frombuffer(bytes(cloud.data) if not isinstance(cloud.data, bytes) else cloud.data,
                        dtype=np.uint8)
    rows = buf[:cloud.row_step * cloud.height].reshape(cloud.height, cloud.row_step)
    rows = rows[:, :cloud.width * cloud.point_step]
    return np.ascontiguousarray(rows).view(dtype).reshape(-1)


def array_to_cloud(array, header):
    """Dense unorganised PointCloud2 of a structured array (fields packed in dtype order)."""
    packed = np.empty(array.shape[0], dtype=[(name, array.dtype[name]) for name in array.dtype.names])
    for name in array.dtype.names:
        packed[name] = array[name]
    cloud = PointCloud2()
    cloud.header = header
    cloud.height = 1
    cloud.width = packed.shape[0]
    cloud.fields = [PointField(name=name, offset=packed.dtype.fields[name][1],
                               datatype=_FIELD_OF_NUMPY[packed.dtype[name]], count=1)
                    for name in packed.dtype.names]
    cloud.is_bigendian = False
    cloud.point_step = packed.dtype.itemsize
    cloud.row_step = cloud.point_step * cloud.width
    cloud.is_dense = True
    cloud.data = packed.tobytes()
    return cloud
