"""Everything logged during one mission, in plain numpy, saved next to the report.

The run_mission recorder fills it from ROS messages; the metrics and figures read it. Saved as
one compressed .npz (mission_log.npz) so a report can be redrawn later without ROS:
`python3 -m andabata_bringup.report DIR`.
"""
import json
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

# One map row: scan_id, map_index, stamp [s], centre x, y [m], heading, goal direction, chosen
# direction [rad], valid (0/1). Labels and radii are stored beside it.
MAP_COLUMNS = ('scan_id', 'map_index', 'stamp', 'x', 'y', 'heading', 'goal_direction',
               'direction', 'valid')


@dataclass
class PolarMap:
    scan_id: int
    map_index: int
    stamp: float                 # sim time the map was built [s]
    center: tuple                # (x, y) in odom [m]
    radii: np.ndarray            # (A + 1,) annulus boundaries [m]
    labels: np.ndarray           # (S, A) PolarTraversabilityMap cell labels
    heading: float = float('nan')         # [rad]
    goal_direction: float = float('nan')  # [rad]
    direction: float = float('nan')       # chosen direction [rad]
    valid: bool = True
    scan_stamp: float = float('nan')      # start of acquisition of its 3D scan [s]


@dataclass
class MissionLog:
    """Time series in sim seconds, positions in metres east/north of the world origin."""
    truth: np.ndarray = field(default_factory=lambda: np.zeros((0, 7)))  # t x y z roll pitch yaw
    gps: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))    # t east north
    odom: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))   # t x y yaw (robot's own)
    waypoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # east north
    proximity_radius: float = 3.0
    start: Optional[tuple] = None            # x, y, yaw of the start
    collisions: List[tuple] = field(default_factory=list)  # (t, what it touched)
    respawns: List[tuple] = field(default_factory=list)    # (t, node) a node died and came back
    scans: List[dict] = field(default_factory=list)        # stamp, points, per-label counts
    # scan stamp -> (N, 4) x y z label
    clouds: Dict[float, np.ndarray] = field(default_factory=dict)
    maps: List[PolarMap] = field(default_factory=list)
    levelled_points: List[int] = field(default_factory=list)  # points per levelled 3D scan
    # topic -> {scan stamp: wall time of arrival [s]}
    arrivals: Dict[str, Dict[float, float]] = field(default_factory=dict)
    waypoint_times: List[float] = field(default_factory=list)  # sim time each waypoint was reached
    t_start: Optional[float] = None          # sim time the mission started
    t_end: Optional[float] = None            # sim time it ended
    wall_duration_s: Optional[float] = None  # wall time from start to end
    success: bool = False
    reason: str = 'unknown'
    waypoints_reached: int = 0
    world_name: str = ''
    mission_name: str = ''
    seed: Optional[int] = None

    def save(self, path):
        maps = np.array([[m.scan_id, m.map_index, m.stamp, m.center[0], m.center[1], m.heading,
                          m.goal_direction, m.direction, float(m.valid)] for m in self.maps],
                        dtype=float).reshape(-1, len(MAP_COLUMNS))
        map_labels = (np.stack([m.labels for m in self.maps]) if self.maps
                      else np.zeros((0, 0, 0), np.uint8))
        map_radii = np.stack([m.radii for m in self.maps]) if self.maps else np.zeros((0, 0))
        map_scan_stamps = np.array([m.scan_stamp for m in self.maps], dtype=float)
        meta = {k: getattr(self, k) for k in (
            'proximity_radius', 'start', 'collisions', 'respawns', 'scans', 'levelled_points',
            'waypoint_times', 't_start', 't_end', 'wall_duration_s', 'success', 'reason',
            'waypoints_reached', 'world_name', 'mission_name', 'seed')}
        meta['arrivals'] = {topic: [[s, w] for s, w in table.items()]
                            for topic, table in self.arrivals.items()}
        meta['cloud_stamps'] = list(self.clouds)
        clouds = {'cloud_%d' % i: c for i, c in enumerate(self.clouds.values())}
        np.savez_compressed(path, truth=self.truth, gps=self.gps, odom=self.odom,
                            waypoints=self.waypoints, maps=maps, map_labels=map_labels,
                            map_radii=map_radii, map_scan_stamps=map_scan_stamps,
                            meta=np.array(json.dumps(meta)), **clouds)

    @classmethod
    def load(cls, path):
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data['meta']))
            log = cls(truth=data['truth'], gps=data['gps'], odom=data['odom'],
                      waypoints=data['waypoints'])
            for key, value in meta.items():
                if key not in ('arrivals', 'cloud_stamps'):
                    setattr(log, key, value)
            log.start = tuple(log.start) if log.start is not None else None
            log.collisions = [tuple(c) for c in log.collisions]
            log.respawns = [tuple(r) for r in log.respawns]
            log.arrivals = {topic: {float(s): float(w) for s, w in rows}
                            for topic, rows in meta['arrivals'].items()}
            log.clouds = {float(s): data['cloud_%d' % i]
                          for i, s in enumerate(meta['cloud_stamps'])}
            for row, labels, radii, scan_stamp in zip(data['maps'], data['map_labels'],
                                                      data['map_radii'], data['map_scan_stamps']):
                r = dict(zip(MAP_COLUMNS, row))
                log.maps.append(PolarMap(
                    scan_id=int(r['scan_id']), map_index=int(r['map_index']), stamp=r['stamp'],
                    center=(r['x'], r['y']), radii=radii, labels=labels, heading=r['heading'],
                    goal_direction=r['goal_direction'], direction=r['direction'],
                    valid=bool(r['valid']), scan_stamp=float(scan_stamp)))
        return log
