"""Mission metrics (metrics.json) from a MissionLog and the world's ground truth."""
import math

import numpy as np

from andabata_bringup.world_view import points_in_polygon, polygon_distances, rectangle

# Robot footprint for clearance (the URDF's chassis: 0.67 m long, 0.54 m wide).
ROBOT_LENGTH = 0.67  # [m]
ROBOT_WIDTH = 0.54   # [m]
# Clearance is computed on samples this far apart along the path [m]: the ground truth comes at
# a high rate and neighbouring samples add nothing.
CLEARANCE_STEP = 0.05
# Latency stages: (name, upstream topic, downstream topic). Clouds keep the stamp of their 3D
# scan through the chain; the first map of a scan carries it as scan_stamp.
STAGES = (('features', 'points/levelled', 'points/features'),
          ('classifier', 'points/features', 'points/classified'),
          ('map', 'points/classified', 'traversability_map'),
          ('perception_to_map', 'points/levelled', 'traversability_map'))

# The paper's simulated reference run (section 5), shown beside ours in the report.
PAPER = {'path_length_m': 161.0, 'duration_s': 600.0, 'scans': 186, 'maps': 558,
         'points_per_scan_mean': 32000, 'climb_m': 2.15}


def path_length(xy):
    """Horizontal length [m] of a polyline (N, 2)."""
    xy = np.asarray(xy, dtype=float)
    if len(xy) < 2:
        return 0.0
    return float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1)))


def resample_by_distance(truth, step):
    """Rows of truth (t x y ...) at least `step` metres apart (first and last kept)."""
    if len(truth) < 2:
        return truth
    keep = [0]
    last = truth[0, 1:3]
    for i in range(1, len(truth)):
        if np.hypot(*(truth[i, 1:3] - last)) >= step:
            keep.append(i)
            last = truth[i, 1:3]
    if keep[-1] != len(truth) - 1:
        keep.append(len(truth) - 1)
    return truth[keep]


def robot_footprints(truth):
    """(N, 4, 2) chassis rectangles at the poses of truth rows (t x y z roll pitch yaw)."""
    return np.stack([rectangle(r[1], r[2], ROBOT_LENGTH, ROBOT_WIDTH, r[6]) for r in truth]) \
        if len(truth) else np.zeros((0, 4, 2))


def min_clearance(truth, world, step=CLEARANCE_STEP):
    """Smallest distance [m] between the chassis footprint and any hazard, and its class."""
    samples = resample_by_distance(np.asarray(truth), step)
    if not len(samples):
        return float('nan'), None
    feet = robot_footprints(samples)
    best, best_cls = float('inf'), None
    reach = math.hypot(ROBOT_LENGTH, ROBOT_WIDTH) / 2
    for obstacle in world.hazards():
        centre = obstacle.polygon.mean(axis=0)
        radius = np.max(np.linalg.norm(obstacle.polygon - centre, axis=1))
        near = np.linalg.norm(samples[:, 1:3] - centre, axis=1) - radius - reach
        # Only poses that can beat the best so far need the exact polygon distance.
        idx = np.nonzero(near < best)[0]
        if not len(idx):
            continue
        d = polygon_distances(feet[idx], obstacle.polygon).min()
        if d < best:
            best, best_cls = float(d), obstacle.cls
    return (best if math.isfinite(best) else float('nan')), best_cls


def ditch_time(truth, world):
    """Sim time [s] the robot's centre spent over a ditch footprint."""
    truth = np.asarray(truth)
    if len(truth) < 2 or not world.ditches():
        return 0.0
    inside = np.zeros(len(truth), dtype=bool)
    for ditch in world.ditches():
        inside |= points_in_polygon(truth[:, 1:3], ditch.polygon)
    dt = np.diff(truth[:, 0])
    return float(np.sum(dt[inside[:-1]]))


def climb(truth):
    """Total height climbed plus descended [m], with a 5 cm dead band against bumps."""
    z = np.asarray(truth)[:, 3] if len(truth) else np.zeros(0)
    if len(z) < 2:
        return 0.0
    total, ref = 0.0, z[0]
    for value in z[1:]:
        if abs(value - ref) >= 0.05:
            total += abs(value - ref)
            ref = value
    return float(total)


def collision_events(collisions, gap=1.0):
    """Number of distinct contacts: contact messages closer than `gap` s belong to one event."""
    times = sorted(float(c[0]) for c in collisions)
    events, last = 0, None
    for t in times:
        if last is None or t - last > gap:
            events += 1
        last = t
    return events


def stage_latencies(arrivals):
    """{stage: {'median': ms, 'p95': ms, 'n': count}} from wall arrival times per topic.

    arrivals maps a topic to {scan stamp: wall time of arrival [s]}; a stage's latency is the
    difference between the arrival of the same scan downstream and upstream.
    """
    result = {}
    for name, up, down in STAGES:
        a, b = arrivals.get(up, {}), arrivals.get(down, {})
        common = sorted(set(a) & set(b))
        ms = np.array([(b[s] - a[s]) * 1000.0 for s in common])
        ms = ms[ms >= 0]
        if len(ms):
            result[name] = {'median': float(np.median(ms)), 'p95': float(np.percentile(ms, 95)),
                            'n': int(len(ms))}
    return result


def mission_window(log):
    """Rows of the ground truth between mission start and end."""
    truth = np.asarray(log.truth)
    if not len(truth):
        return truth
    t0 = log.t_start if log.t_start is not None else truth[0, 0]
    t1 = log.t_end if log.t_end is not None else truth[-1, 0]
    return truth[(truth[:, 0] >= t0) & (truth[:, 0] <= t1)]


def compute_metrics(log, world):
    """The metrics.json dictionary (keys documented in the package README)."""
    truth = mission_window(log)
    duration = float(truth[-1, 0] - truth[0, 0]) if len(truth) > 1 else 0.0
    if log.t_start is not None and log.t_end is not None:
        duration = float(log.t_end - log.t_start)
    clearance, clearance_cls = min_clearance(truth, world)
    points = log.levelled_points or [s['points'] for s in log.scans]
    straight = 0.0
    if len(log.waypoints) and len(truth):
        # The mission is over within the proximity radius of the last waypoint.
        route = np.vstack([truth[:1, 1:3], np.asarray(log.waypoints)])
        straight = max(path_length(route) - log.proximity_radius, 0.0)
    travelled = path_length(truth[:, 1:3]) if len(truth) else 0.0
    wall = log.wall_duration_s
    metrics = {
        'success': bool(log.success),
        'reason': log.reason,
        'waypoints_reached': int(log.waypoints_reached),
        'waypoints_total': int(len(log.waypoints)),
        'path_length_m': travelled,
        'straight_line_m': straight,
        'path_length_ratio': travelled / straight if straight > 0 else float('nan'),
        'duration_s': duration,
        'scans': int(len(log.scans)),
        'points_per_scan_mean': float(np.mean(points)) if len(points) else 0.0,
        'maps': int(len(log.maps)),
        'collisions': collision_events(log.collisions),
        'respawns': [name for _, name in log.respawns],
        'ditch_time_s': ditch_time(truth, world),
        'min_clearance_m': clearance,
        'min_clearance_class': clearance_cls,
        'climb_m': climb(truth),
        'latency_ms': stage_latencies(log.arrivals),
        'rtf': duration / wall if wall else float('nan'),
        'wall_time_s': wall,
        'world': log.world_name,
        'mission': log.mission_name,
        'seed': log.seed,
    }
    return metrics


def json_safe(value):
    """NaN/inf become None so metrics.json is strict JSON."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, np.generic):
        return json_safe(value.item())
    return value
