"""Why a message a navigation node reads cannot be used, or '' (plain values in, no ROS).

The nodes drop such a message with a throttled error naming the reason and carry on with the
last good one (or stop when that grows stale): a NaN, an impossible value or a stamp from the
future must never steer the robot, centre a map or move a mission on (issue 15's fuzz of the
internal topics, fault_internal_fuzz.test).
"""
import math

import numpy as np

from andabata_navigation.labels import (POINT_INDEFINITE, POINT_NO_RETURN, POINT_NONE,
                                        POINT_NONTRAVERSABLE, POINT_TRAVERSABLE)
from andabata_navigation.odometry import check_unit_quaternion

POINT_LABELS = (POINT_NONE, POINT_TRAVERSABLE, POINT_NONTRAVERSABLE, POINT_INDEFINITE,
                POINT_NO_RETURN)


def stamp_problem(stamp, now, max_ahead, zero_ok=True):
    """stamp, now [s] ROS time; max_ahead [s]: how far ahead of the clock a stamp may lie (a
    message from before the clock jumped back, or a wrong one). zero_ok False: a zero stamp
    once the clock runs is no time at all."""
    if not zero_ok and stamp == 0.0 and now > 0.0:
        return 'stamped zero'
    if stamp - now > max_ahead:
        return 'stamped %.3f s ahead of the clock (max_ahead %.1f s)' % (stamp - now, max_ahead)
    return ''


def frame_problem(frame_id, expected):
    if frame_id.lstrip('/') != expected:
        return 'frame %r, expected %r' % (frame_id, expected)
    return ''


def pose_problem(position, orientation):
    """position (x, y, z) [m], orientation quaternion (x, y, z, w) of an odometry message."""
    if not all(math.isfinite(v) for v in position):
        return 'position %s is not finite' % (tuple(position),)
    try:
        check_unit_quaternion(*orientation)
    except ValueError as err:
        return str(err)
    return ''


def goal_problem(active, valid, direction, distance, speed):
    """A navigation_goal: a valid one needs a finite direction [rad] and distance >= 0 [m];
    speed [m/s] >= 0 (0: the steering's default)."""
    if active and valid and not (math.isfinite(direction) and math.isfinite(distance)
                                 and distance >= 0.0):
        return 'valid goal with direction %r rad, distance %r m' % (direction, distance)
    if not (math.isfinite(speed) and speed >= 0.0):
        return 'speed %r m/s' % speed
    return ''


def direction_problem(valid, direction, heading):
    """A motion_direction: a valid one needs a finite direction and heading [rad]."""
    if valid and not (math.isfinite(direction) and math.isfinite(heading)):
        return 'valid direction %r rad (heading %r rad)' % (direction, heading)
    return ''


def label_problem(labels):
    """labels: the point labels of a classified cloud; each must be a PointLabel value."""
    unknown = np.setdiff1d(np.unique(labels), POINT_LABELS)
    if unknown.size:
        return 'labels %s are no PointLabel value %s' % (unknown[:5].tolist(),
                                                        list(POINT_LABELS))
    return ''
