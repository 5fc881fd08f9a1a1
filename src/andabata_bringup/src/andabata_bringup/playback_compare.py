"""Live run versus its rosbag playback: same 3D scans, same maps, same point labels?

Both runs are MissionLogs with every classified cloud kept. Only scans that started well before
the end of the recording are compared (`margin`, default two scan periods): the live run stops
the moment the mission ends, so its last scan may be cut where the playback finishes it, or the
other way round.
"""
import numpy as np

SCAN_PERIOD = 3.3  # [s] t_s of the paper: one 3D scan per half turn of the scanner


def _scan_stamps(log, t_max):
    return sorted(s['stamp'] for s in log.scans if s['stamp'] <= t_max)


def _maps_per_scan(log, stamps):
    keep = set(round(s, 3) for s in stamps)
    counts = {}
    for m in log.maps:
        key = round(m.scan_stamp, 3)
        if key in keep:
            counts[key] = counts.get(key, 0) + 1
    return counts


def _match(stamps_a, stamps_b, tol=1e-3):
    """Pairs of stamps equal within tol."""
    b = np.asarray(stamps_b)
    pairs = []
    for s in stamps_a:
        if len(b):
            i = int(np.argmin(np.abs(b - s)))
            if abs(b[i] - s) <= tol:
                pairs.append((s, float(b[i])))
    return pairs


def label_agreement(cloud_a, cloud_b):
    """Fraction of points with the same label; points matched by index when the clouds have
    the same size and the same coordinates, else by nearest neighbour (within 1 cm)."""
    if cloud_a is None or cloud_b is None or not len(cloud_a) or not len(cloud_b):
        return float('nan'), 0
    if len(cloud_a) == len(cloud_b) and np.allclose(cloud_a[:, :3], cloud_b[:, :3], atol=0.01):
        return float(np.mean(cloud_a[:, 3] == cloud_b[:, 3])), len(cloud_a)
    from scipy.spatial import cKDTree
    dist, idx = cKDTree(cloud_b[:, :3]).query(cloud_a[:, :3], distance_upper_bound=0.01)
    found = np.isfinite(dist)
    same = cloud_a[found, 3] == cloud_b[idx[found], 3]
    # Points of a without a partner in b count as disagreements.
    return float(np.sum(same) / len(cloud_a)), len(cloud_a)


def compare(live, playback, t_end=None, margin=2 * SCAN_PERIOD):
    """Counts and label agreement over the scans that started before t_end - margin."""
    if t_end is None:
        t_end = max([s['stamp'] for s in live.scans] or [0.0]) + SCAN_PERIOD
    t_max = t_end - margin
    live_stamps = _scan_stamps(live, t_max)
    play_stamps = _scan_stamps(playback, t_max)
    pairs = _match(live_stamps, play_stamps)
    live_maps = _maps_per_scan(live, live_stamps)
    play_maps = _maps_per_scan(playback, play_stamps)
    agree, total = 0.0, 0
    for a, b in pairs:
        frac, n = label_agreement(live.clouds.get(round(a, 6)), playback.clouds.get(round(b, 6)))
        if n:
            agree += frac * n
            total += n
    return {
        'window_end': t_max,
        'scans_live': len(live_stamps), 'scans_playback': len(play_stamps),
        'scans_matched': len(pairs),
        'maps_live': int(sum(live_maps.values())), 'maps_playback': int(sum(play_maps.values())),
        'points_compared': int(total),
        'label_agreement': agree / total if total else float('nan'),
    }
