"""Steering of the paper (eqs. 5-6 and 11) and the watchdogs that stop the robot.

At each compass update: omega = g * delta toward the chosen direction, v = v_sp, then the
saturation of eqs. (5)-(6): when a tread setpoint v_sp -/+ y_icr * omega exceeds v_max, both
v and omega are divided by e = (|v| + y_icr |omega|) / v_max, which keeps the turning radius.

Recovery modes (ours): TURN turns in place to face the direction (v = 0); REVERSE backs up
with the rear toward the direction, v = -v_sp max(0, cos delta).

Near field (ours, `near_field`): the speed toward the way ahead (behind, reversing) is scaled by
the factor near_field.NearField gives at each 2D scan; no such factor for scan_timeout stops.

Turning slowdown (ours, `slow_turns`): v = v_sp max(0, cos delta). With the paper's constant v
a new direction far from the heading makes the robot drive a wide arc, and near an obstacle the
arc sweeps its corner into it; this way it turns (almost) in place first.
"""
import math
from dataclasses import dataclass

STOP_NO_MISSION = 'no_mission'
STOP_NO_DIRECTION = 'no_direction'
STOP_STALE_MAP = 'stale_map'
STOP_IMU_SILENT = 'imu_silent'
STOP_STALE_GOAL = 'stale_goal'
STOP_STALE_SCAN = 'stale_scan'
DRIVING = 'driving'
# Modes of MotionDirection (the node maps the message constants onto these).
MODE_DRIVE, MODE_TURN, MODE_REVERSE = 0, 1, 2


def saturate(v, omega, y_icr, v_max):
    """Eqs. (5)-(6): scale (v, omega) so that no tread exceeds v_max; the ratio v / omega stays."""
    e = (abs(v) + y_icr * abs(omega)) / v_max
    if e > 1.0:
        return v / e, omega / e
    return v, omega


def stale(now, stamp, timeout):
    """No stamp [s], older than timeout [s] at now, or as far ahead of now: data from before
    the clock went back (a bag played with --loop, a restarted simulation) is not fresh."""
    return stamp is None or abs(now - stamp) > timeout


def wrap_angle(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass
class SteeringParams:
    v_sp: float = 0.3          # [m/s]
    g: float = 1.0             # [1/s]
    map_timeout: float = 6.6   # [s]
    imu_timeout: float = 0.2   # [s]
    goal_timeout: float = 2.0  # [s]
    slow_turns: bool = False   # v scaled by max(0, cos delta)
    near_field: bool = False   # v scaled by the near-field factors of the newest 2D scan
    scan_timeout: float = 0.2  # [s] near field: newest factors older than this -> stop


class Steering:
    """Keeps the latest direction, goal state and IMU time; commands (v, omega, reason)."""

    def __init__(self, y_icr, v_max, params=None):
        if not y_icr > 0.0 or not v_max > 0.0:
            raise ValueError('y_icr and v_max must be > 0, got %r, %r' % (y_icr, v_max))
        self.y_icr, self.v_max = float(y_icr), float(v_max)
        self.params = params or SteeringParams()
        self.direction = None        # [rad] chosen direction, None when the last one was invalid
        self.map_stamp = None        # [s] stamp of the map it was chosen on
        self.mission_active = False
        self.mission_speed = 0.0     # [m/s] 0 = params.v_sp
        self.goal_time = None        # [s] when the last goal message was received
        self.imu_time = None         # [s] stamp of the newest IMU message
        self.mode = MODE_DRIVE       # DRIVE, TURN (in place) or REVERSE (recovery steps)
        self.near_field_stamp = None  # [s] stamp of the scan of the near-field factors
        self.near_field_limits = (1.0, 1.0)  # [-] factors on v forward, backward

    def set_near_field(self, stamp, forward, backward):
        """Speed factors in [0, 1] toward the front and the rear from the 2D scan of stamp [s]."""
        self.near_field_stamp = float(stamp)
        self.near_field_limits = tuple(min(1.0, max(0.0, float(f))) if math.isfinite(f) else 0.0
                                       for f in (forward, backward))

    def bad_scan(self):
        """A 2D scan that cannot be used (negative ranges, wrong sizes): no near-field factors
        from now on, so with the near field on the robot stops at the next command instead of
        driving on the last factors for scan_timeout."""
        self.near_field_stamp = None

    def set_direction(self, valid, direction, map_stamp, mode=MODE_DRIVE):
        self.direction = float(direction) if valid and math.isfinite(direction) else None
        self.map_stamp = float(map_stamp)
        self.mode = mode if mode in (MODE_DRIVE, MODE_TURN, MODE_REVERSE) else MODE_DRIVE

    def set_goal(self, active, speed, now):
        self.mission_active = bool(active)
        self.mission_speed = float(speed) if math.isfinite(speed) and speed > 0.0 else 0.0
        self.goal_time = float(now)

    def stop_reason(self, now):
        """Why the robot must stand still at time now, or None."""
        p = self.params
        if stale(now, self.imu_time, p.imu_timeout):
            return STOP_IMU_SILENT
        if stale(now, self.goal_time, p.goal_timeout):
            return STOP_STALE_GOAL
        if not self.mission_active:
            return STOP_NO_MISSION
        if stale(now, self.map_stamp, p.map_timeout):
            return STOP_STALE_MAP
        if self.direction is None:
            return STOP_NO_DIRECTION
        if p.near_field and stale(now, self.near_field_stamp, p.scan_timeout):
            return STOP_STALE_SCAN
        return None

    def on_imu(self, now, heading, stamp=None):
        """Command at an IMU update stamped `stamp` (None: now): (v, omega, reason), zero unless
        reason is DRIVING. By stamps, not receipt: a heading late by imu_timeout stops too."""
        self.imu_time = float(now if stamp is None else stamp)
        return self.command(now, heading)

    def on_bad_imu(self, now):
        """An IMU message that cannot be used (e.g. not a unit quaternion): zero at once, and
        zero until the next good one, instead of driving on the last heading for imu_timeout."""
        self.imu_time = None
        return self.command(now, float('nan'))

    def command(self, now, heading):
        reason = self.stop_reason(now)
        if reason is not None or not math.isfinite(heading):
            return 0.0, 0.0, reason or STOP_IMU_SILENT
        v = self.mission_speed or self.params.v_sp
        if self.mode == MODE_REVERSE:   # the rear leads: face away from the direction
            delta = wrap_angle(self.direction + math.pi - heading)
            v = -v * max(0.0, math.cos(delta))
        else:
            delta = wrap_angle(self.direction - heading)
            if self.mode == MODE_TURN:
                v = 0.0
            elif self.params.slow_turns:
                v *= max(0.0, math.cos(delta))
        if self.params.near_field:
            v *= self.near_field_limits[0 if v > 0.0 else 1]
        omega = self.params.g * delta
        v, omega = saturate(v, omega, self.y_icr, self.v_max)
        return v, omega, DRIVING
