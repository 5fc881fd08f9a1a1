"""Labels the points of a feature cloud with the forest; indefinite points stay indefinite."""
import numpy as np

from andabata_msgs.cloud_arrays import CLASSIFIED, check_fields
from andabata_msgs.msg import PointLabel


def required_fields(forest):
    return ['x', 'y', 'z', 'valid'] + forest.feature_names


def classify_points(points, forest):
    """(structured array (x, y, z, label), number of valid points with a non-finite feature)
    for a structured array of the feature cloud's points.

    Points with valid == 0 (fewer than five neighbours) get INDEFINITE, and so do valid ones
    with a NaN or infinite feature (the extractor never writes one: a caller names them); the
    others the forest's TRAVERSABLE / NONTRAVERSABLE. Raises CloudLayoutError if a needed field
    is missing or has the wrong type."""
    check_fields(points, required_fields(forest),
                 dict.fromkeys(['x', 'y', 'z'] + forest.feature_names, np.float32))
    out = np.zeros(points.shape[0], dtype=CLASSIFIED)
    for axis in 'xyz':
        out[axis] = points[axis]
    valid = points['valid'] != 0
    out['label'] = PointLabel.INDEFINITE
    nonfinite = 0
    if valid.any():
        features = np.stack([points[n][valid] for n in forest.feature_names], axis=1)
        finite = np.isfinite(features).all(axis=1)
        nonfinite = int(finite.size - np.count_nonzero(finite))
        labels = np.full(features.shape[0], PointLabel.INDEFINITE, dtype=np.uint32)
        labels[finite] = forest.predict(features[finite])
        out['label'][valid] = labels
    return out, nonfinite


def no_return_points(points):
    """Structured array (x, y, z, label = NO_RETURN) of a points/no_return cloud's points.

    Raises CloudLayoutError if x, y, z are missing or not float32."""
    check_fields(points, types=dict.fromkeys('xyz', np.float32))
    out = np.zeros(points.shape[0], dtype=CLASSIFIED)
    for axis in 'xyz':
        out[axis] = points[axis]
    out['label'] = PointLabel.NO_RETURN
    return out


class NoReturnMerger(object):
    """Appends the no-return points of the same stamp to each classified cloud.

    The scan assembler publishes points/no_return (possibly empty) right after points/levelled
    of the same half turn, so the no-return cloud is normally here before the classified cloud
    it belongs to (features take longer than the no-return regions). A classified cloud is released
    - at once with its no-return points when they are here (appended after the classified
      points, whose order stays that of points/features),
    - at once as it is when a no-return cloud of a later stamp has already arrived (its own was
      lost: one topic arrives in order),
    - as it is once it has waited `max_wait` seconds (the caller's clock, wall time in the node).
    Keys are any ordered stamps (nanoseconds in the node). `cache_size` no-return clouds are kept.
    Every method returns the list of (key, payload, points) released, in key order."""

    def __init__(self, max_wait, cache_size=8):
        self.max_wait = max_wait
        self.cache_size = cache_size
        self.no_return = {}     # key -> structured array (x, y, z, label)
        self.newest_no_return = None
        self.pending = []       # (key, payload, points, deadline)

    def add_no_return(self, key, points):
        released = []
        if self.newest_no_return is not None and key < self.newest_no_return:
            # the stamps went backwards (simulator restart, bag loop): start over
            released = [(k, p, pts) for k, p, pts, _ in self.pending]
            self.clear()
        self.no_return[key] = points
        self.newest_no_return = key
        while len(self.no_return) > self.cache_size:
            del self.no_return[min(self.no_return)]
        waiting = []
        for item in self.pending:
            k = item[0]
            if k == key:
                released.append((k, item[1], np.concatenate([item[2], points])))
            elif k < key:
                released.append((k, item[1], item[2]))
            else:
                waiting.append(item)
        self.pending = waiting
        return released

    def add_classified(self, key, payload, points, now):
        """payload: anything the caller needs back with the cloud (its header)."""
        released = self.expire(now)
        decided = key in self.no_return or self.max_wait <= 0.0 or (
            self.newest_no_return is not None and key < self.newest_no_return)
        if not decided:
            self.pending.append((key, payload, points, now + self.max_wait))
            self.pending.sort(key=lambda item: item[0])
            return released
        # Clouds still waiting with earlier stamps go first (and cannot get theirs any more:
        # it would have come before this one's), so the output stays in stamp order.
        released += [(k, p, pts) for k, p, pts, _ in self.pending if k < key]
        self.pending = [item for item in self.pending if item[0] >= key]
        if key in self.no_return:
            points = np.concatenate([points, self.no_return[key]])
        return released + [(key, payload, points)]

    def expire(self, now):
        released = [(k, p, pts) for k, p, pts, deadline in self.pending if deadline <= now]
        self.pending = [item for item in self.pending if item[3] > now]
        return released

    def clear(self):
        self.no_return.clear()
        self.newest_no_return = None
        self.pending = []
