"""Live run versus its rosbag playback: same 3D scans, same maps, same point labels?

Both runs are MissionLogs with every classified cloud kept. A 3D scan is compared only when
both stacks could see it whole, so the window is exact whatever the start-up order or the load:
- it starts (first 2D scan, its stamp) after the first 2D scan of the bag plus `startup`: the
  playback's assembler always discards the half turn it wakes up in, and needs the first TF
  built from the bag;
- it starts after the live stack's first 3D scan: the live assembler, too, discards the half
  turn it woke up in, which may be later than the start of the recording; and the first scan
  is mapped before the synchronous simulator's hold is armed (by that first map), so its maps
  come at load-dependent sim times (a later scan may cut them short);
- it ended (stamp + SCAN_PERIOD) at least `settle` before the recording stopped, so both runs
  had the sim time to classify it and build all its maps.
Inside that window every scan of one run must have its twin (same stamp) in the other: a scan
lost or invented by the playback shows as unequal counts.
"""
import numpy as np

SCAN_PERIOD = 3.3  # [s] t_s of the paper: one 3D scan per half turn of the scanner
STAMP_TOLERANCE = 1e-3  # [s] two scans are the same when their stamps agree within this


def window(live, bag_start, bag_end, startup=0.5, settle=SCAN_PERIOD):
    """(first, last) scan stamps [s] worth comparing, from the bag's sensor data span
    [bag_start, bag_end] (header stamps of its first and last 2D scans) and the live log."""
    first = bag_start + startup
    live_stamps = [s['stamp'] for s in live.scans]
    if live_stamps:
        first = max(first, min(live_stamps) + STAMP_TOLERANCE)
    end = bag_end if live.t_end is None else min(bag_end, live.t_end)
    return first, end - settle - SCAN_PERIOD


def _scan_stamps(log, first, last):
    return sorted(s['stamp'] for s in log.scans if first <= s['stamp'] <= last)


def _maps_per_scan(log, stamps):
    keep = set(round(s, 3) for s in stamps)
    counts = {}
    for m in log.maps:
        key = round(m.scan_stamp, 3)
        if key in keep:
            counts[key] = counts.get(key, 0) + 1
    return counts


def _match(stamps_a, stamps_b, tol=STAMP_TOLERANCE):
    """Pairs of stamps equal within tol."""
    b = np.asarray(stamps_b)
    pairs = []
    for s in stamps_a:
        if len(b):
            i = int(np.argmin(np.abs(b - s)))
            if abs(b[i] - s) <= tol:
                pairs.append((s, float(b[i])))
    return pairs


def label_agreement(cloud_a, cloud_b, radius=0.1):
    """Fraction of points with the same label.

    Clouds of the same size hold the same beams in the same order (the assembler keeps a beam
    by its range alone, and both runs read the same ranges), so they are matched by index even
    when odometry moved them a little: the playback integrates its own odometry, and a stutter
    of rosbag play under load leaves it a few cm off the live one. Otherwise (a beam more or
    less, e.g. one at the edge of a crop box) points are matched by nearest neighbour within
    `radius` [m], a few times that odometry error.
    """
    if cloud_a is None or cloud_b is None or not len(cloud_a) or not len(cloud_b):
        return float('nan'), 0
    if len(cloud_a) == len(cloud_b):
        return float(np.mean(cloud_a[:, 3] == cloud_b[:, 3])), len(cloud_a)
    from scipy.spatial import cKDTree
    dist, idx = cKDTree(cloud_b[:, :3]).query(cloud_a[:, :3], distance_upper_bound=radius)
    found = np.isfinite(dist)
    same = cloud_a[found, 3] == cloud_b[idx[found], 3]
    # Points of a without a partner in b count as disagreements.
    return float(np.sum(same) / len(cloud_a)), len(cloud_a)


def compare(live, playback, bag_start, bag_end, **kwargs):
    """Counts and label agreement over the scans of window(live, bag_start, bag_end)."""
    first, last = window(live, bag_start, bag_end, **kwargs)
    live_stamps = _scan_stamps(live, first, last)
    play_stamps = _scan_stamps(playback, first, last)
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
        'window': (first, last),
        'scans_live': len(live_stamps), 'scans_playback': len(play_stamps),
        'scans_matched': len(pairs),
        'maps_live': int(sum(live_maps.values())), 'maps_playback': int(sum(play_maps.values())),
        'points_compared': int(total),
        'label_agreement': agree / total if total else float('nan'),
    }
