"""Labels the points of a feature cloud with the forest; indefinite points stay indefinite."""
import numpy as np

from andabata_msgs.msg import PointLabel

from andabata_perception.cloud_arrays import CloudLayoutError

OUTPUT_DTYPE = np.dtype([('x', np.float32), ('y', np.float32), ('z', np.float32), ('label', np.uint32)])


def required_fields(forest):
    return ['x', 'y', 'z', 'valid'] + forest.feature_names


def classify_points(points, forest):
    """Structured array (x, y, z, label) for a structured array of the feature cloud's points.

    Points with valid == 0 (fewer than five neighbours) get INDEFINITE; the others the forest's
    TRAVERSABLE / NONTRAVERSABLE. Raises CloudLayoutError if a needed field is missing or has
    the wrong type."""
    names = points.dtype.names or ()
    missing = [n for n in required_fields(forest) if n not in names]
    if missing:
        raise CloudLayoutError('missing fields %s (cloud has %s)' % (missing, list(names)))
    for n in ['x', 'y', 'z'] + forest.feature_names:
        if points.dtype[n] != np.float32:
            raise CloudLayoutError('field %r is %s, expected float32' % (n, points.dtype[n]))
    out = np.zeros(points.shape[0], dtype=OUTPUT_DTYPE)
    for axis in 'xyz':
        out[axis] = points[axis]
    valid = points['valid'] != 0
    out['label'] = PointLabel.INDEFINITE
    if valid.any():
        features = np.stack([points[n][valid] for n in forest.feature_names], axis=1)
        finite = np.isfinite(features).all(axis=1)
        labels = np.full(features.shape[0], PointLabel.INDEFINITE, dtype=np.uint32)
        labels[finite] = forest.predict(features[finite])
        out['label'][valid] = labels
    return out
