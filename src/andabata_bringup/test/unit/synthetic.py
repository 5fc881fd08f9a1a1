"""Hand-built worlds and mission logs for the unit tests."""
import numpy as np

from andabata_bringup.mission_log import MissionLog, PolarMap
from andabata_bringup.world_view import Obstacle, WorldView, circle, rectangle

RADII = np.array([0.730, 1.510, 2.343, 3.232, 4.183, 5.198, 6.282, 7.441, 8.678, 10.000])


def world():
    """Flat-ish 40 m square, a rock at (10, 1), a ditch at (20, 5), a puddle and a tree."""
    xs = np.linspace(-20, 20, 81)
    heights = 0.5 * np.sin(xs / 6.0)[None, :] * np.ones((81, 1))
    return WorldView(extent=(-20.0, 20.0, -20.0, 20.0), heights=heights, obstacles=[
        Obstacle('rock', circle(10.0, 1.0, 0.5), 0.8),
        Obstacle('ditch', rectangle(20.0, 5.0, 2.0, 6.0), -0.8),
        Obstacle('puddle', circle(0.0, 5.0, 1.0)),
        Obstacle('tree', circle(-5.0, -5.0, 0.2), 5.0, canopy=circle(-5.0, -5.0, 2.0)),
    ])


def straight_log(length=20.0, speed=0.5, rate=50.0, y=0.0):
    """The robot drives east along y from x=0 for `length` m at `speed`, heading east."""
    n = int(length / speed * rate) + 1
    t = np.arange(n) / rate
    x = speed * t
    truth = np.column_stack([t, x, np.full(n, y), 0.1 * x, np.zeros(n), np.zeros(n),
                             np.zeros(n)])
    log = MissionLog(truth=truth, waypoints=np.array([[length, y]]), start=(0.0, y, 0.0))
    log.gps = np.column_stack([t[::50], np.round(x[::50]), np.full(len(t[::50]), round(y))])
    log.t_start, log.t_end = float(t[0]), float(t[-1])
    log.wall_duration_s = float(t[-1]) / 4.0
    rng = np.random.default_rng(1)
    for k, stamp in enumerate(np.arange(0.0, t[-1] - 3.3, 3.3)):
        cloud = np.column_stack([rng.uniform(-10, 10, (1000, 2)) + [speed * stamp, y],
                                 rng.uniform(0, 1, 1000), rng.integers(1, 4, 1000)])
        log.clouds[float(stamp)] = cloud.astype(np.float32)
        log.scans.append({'stamp': float(stamp), 'points': 1000})
        log.levelled_points.append(1200)
        for i in range(3):
            labels = np.ones((32, 9), np.uint8)
            labels[0, 3:] = 2
            labels[5, :] = 0
            log.maps.append(PolarMap(scan_id=k, map_index=i, stamp=stamp + 3.3 + i,
                                     center=(speed * (stamp + 3.3 + i), y), radii=RADII,
                                     labels=labels, heading=0.0, goal_direction=0.1,
                                     direction=0.05, scan_stamp=float(stamp)))
        for topic, delay in (('points/levelled', 0.0), ('points/features', 0.02),
                             ('points/classified', 0.05), ('traversability_map', 0.06)):
            log.arrivals.setdefault(topic, {})[float(stamp)] = 100.0 + stamp + delay
    log.success, log.reason, log.waypoints_reached = True, 'all_reached', 1
    return log
