"""When a mission is over, and why: the judge behind run_mission (no ROS inside).

Fed with ground-truth poses, contacts and the navigator's result in sim time, it ends the
mission on the first of: the navigator's result, a collision, the robot over a ditch, no
progress for `stuck_time` seconds, the time limit, a dead node, or the user's Ctrl-C.
"""
from dataclasses import dataclass
import math

import numpy as np

from andabata_bringup.world_view import points_in_polygon


@dataclass
class Limits:
    """Failure thresholds (defaults in config/mission.yaml)."""
    time_limit: float = 900.0     # [s] sim time from the start of the mission
    stuck_time: float = 60.0      # [s] window over which the robot must move ...
    stuck_distance: float = 0.5   # [m] ... at least this far (horizontally)
    stop_on_collision: bool = True
    stop_on_ditch: bool = True
    judge: bool = True            # False (playback): only node deaths, Ctrl-C and finish() end it


def time_limit_for(start, waypoints, speed, factor=3.0, margin=60.0):
    """Generous sim-time limit [s]: `factor` times the straight route at `speed`, plus margin."""
    route = np.vstack([np.asarray(start, dtype=float)[:2], np.asarray(waypoints, dtype=float)])
    length = float(np.sum(np.linalg.norm(np.diff(route, axis=0), axis=1)))
    return factor * length / max(speed, 1e-3) + margin


class MissionMonitor:
    """Decides success or the reason of failure; `outcome` is None while the mission runs."""

    def __init__(self, limits, ditches=(), waypoints=(), radius=3.0):
        self.limits = limits
        self.ditches = list(ditches)   # convex polygons (V, 2) [m]
        self.waypoints = np.asarray(waypoints, dtype=float).reshape(-1, 2)
        self.radius = radius
        self.t_start = None
        self.outcome = None            # (success, reason) once decided
        self.distance = 0.0            # travelled [m]
        self.waypoint_index = 0        # from the navigator's feedback
        self.waypoints_reached = 0
        self.collisions = 0
        self._last_xy = None
        self._history = []             # (t, distance) for stuck detection
        self.t = None
        self.xy = None

    def start(self, t):
        if self.t_start is None:
            self.t_start = t
            self._history = [(t, self.distance)]

    @property
    def running(self):
        return self.outcome is None

    @property
    def elapsed(self):
        return 0.0 if self.t_start is None or self.t is None else self.t - self.t_start

    def _end(self, success, reason):
        if self.outcome is None:
            self.outcome = (success, reason)

    def on_pose(self, t, x, y):
        """A ground-truth position at sim time t [s]."""
        self.t = t
        xy = np.array([x, y], dtype=float)
        if self._last_xy is not None:
            self.distance += float(np.hypot(*(xy - self._last_xy)))
        self._last_xy = xy
        self.xy = xy
        if self.t_start is None or not self.running or not self.limits.judge:
            return
        if self.limits.stop_on_ditch:
            for poly in self.ditches:
                if points_in_polygon(xy[None], poly)[0]:
                    self._end(False, 'ditch: the robot entered a ditch at (%.1f, %.1f)' % (x, y))
                    return
        self._history.append((t, self.distance))
        while len(self._history) > 1 and self._history[1][0] <= t - self.limits.stuck_time:
            self._history.pop(0)
        t0, d0 = self._history[0]
        if t - t0 >= self.limits.stuck_time and self.distance - d0 < self.limits.stuck_distance:
            self._end(False, 'stuck: moved %.2f m in the last %.0f s' % (
                self.distance - d0, self.limits.stuck_time))
            return
        if t - self.t_start > self.limits.time_limit:
            self._end(False, 'timeout: %.0f s of sim time without reaching waypoint %d of %d' % (
                self.limits.time_limit, self.waypoint_index + 1, len(self.waypoints)))

    def on_clock(self, t):
        """Sim time advances even when no pose arrives (the time limit still applies)."""
        self.t = t
        if self.t_start is not None and self.running and self.limits.judge and \
                t - self.t_start > self.limits.time_limit:
            self._end(False, 'timeout: %.0f s of sim time without reaching waypoint %d of %d' % (
                self.limits.time_limit, self.waypoint_index + 1, len(self.waypoints)))

    def on_collision(self, t, what):
        self.collisions += 1
        if self.t_start is not None and self.running and self.limits.stop_on_collision and \
                self.limits.judge:
            self._end(False, 'collision with %s at t=%.1f s' % (what, t - self.t_start))

    def on_feedback(self, current_index):
        self.waypoint_index = int(current_index)
        self.waypoints_reached = max(self.waypoints_reached, int(current_index))

    def on_result(self, success, reason, waypoints_reached):
        self.waypoints_reached = max(self.waypoints_reached, int(waypoints_reached))
        if not self.limits.judge:
            return
        if success:
            self.waypoints_reached = len(self.waypoints) or self.waypoints_reached
            self._end(True, reason or 'all_reached')
        else:
            self._end(False, 'navigator: %s' % (reason or 'failed'))

    def on_node_died(self, name, exit_code=None):
        code = '' if exit_code is None else ' (exit code %s)' % exit_code
        self._end(False, 'node died: %s%s' % (name, code))

    def finish(self, success, reason):
        """Ends the mission from outside (e.g. the end of a playback)."""
        self._end(success, reason)

    def on_interrupt(self):
        self._end(False, 'interrupted by the user')

    def distance_to_waypoint(self):
        if self.xy is None or self.waypoint_index >= len(self.waypoints):
            return math.nan
        return float(np.hypot(*(self.waypoints[self.waypoint_index] - self.xy)))
