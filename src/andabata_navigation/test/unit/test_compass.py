"""The compass: tilt compensation of a magnetometer reading, declination, stale readings."""
import math

import numpy as np
import pytest

from andabata_navigation.odometry import (Compass, WheelImuOdometry, quaternion_from_euler,
                                          tilt_compensated_yaw)

# A mid-latitude field [T] in ENU: 28 uT horizontal, 35 uT down.
H, Z = 2.8e-5, -3.5e-5


def rotation(roll, pitch, yaw):
    """Body-to-world rotation matrix, ZYX (REP 103)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def body_field(roll, pitch, yaw, declination=0.0):
    """What a magnetometer in the body reads: the world field (magnetic north `declination`
    east of true north) in body axes."""
    world = np.array([H * math.sin(declination), H * math.cos(declination), Z])
    return tuple(rotation(roll, pitch, yaw).T @ world)


def test_level_headings():
    # Facing north the field is along +x; facing east it comes from the left (+y).
    assert tilt_compensated_yaw(body_field(0, 0, math.pi / 2), 0, 0) == pytest.approx(math.pi / 2)
    assert tilt_compensated_yaw(body_field(0, 0, 0.0), 0, 0) == pytest.approx(0.0, abs=1e-12)
    assert abs(tilt_compensated_yaw(body_field(0, 0, math.pi), 0, 0)) == pytest.approx(math.pi)


def test_tilted_headings_are_recovered():
    rng = np.random.default_rng(1)
    for _ in range(200):
        roll, pitch = rng.uniform(-0.6, 0.6, 2)
        yaw = rng.uniform(-math.pi, math.pi)
        got = tilt_compensated_yaw(body_field(roll, pitch, yaw), roll, pitch)
        assert math.remainder(got - yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)


def test_without_tilt_compensation_a_slope_turns_the_heading():
    # The vertical field leaks into the horizontal axes on a 20 deg slope: taking the
    # reading as level would be wrong by tens of degrees; compensated it is exact.
    pitch, yaw = 0.35, 0.0
    b = body_field(0.0, pitch, yaw)
    assert abs(tilt_compensated_yaw(b, 0.0, 0.0) - yaw) > 0.3
    assert tilt_compensated_yaw(b, 0.0, pitch) == pytest.approx(yaw, abs=1e-9)


def test_declination_turns_magnetic_to_true_north():
    d = math.radians(-1.5)   # west
    for yaw in (-2.0, 0.3, 1.4):
        b = body_field(0.1, -0.2, yaw, d)
        assert tilt_compensated_yaw(b, 0.1, -0.2, d) == pytest.approx(yaw, abs=1e-9)
        # ignoring it is off by exactly the declination
        assert tilt_compensated_yaw(b, 0.1, -0.2) == pytest.approx(yaw + d, abs=1e-9)


@pytest.mark.parametrize('field', [(0.0, 0.0, 0.0), (0.0, 0.0, -5e-5), (float('nan'), 0, 0)])
def test_readings_without_a_heading_raise(field):
    with pytest.raises(ValueError, match='compass'):
        tilt_compensated_yaw(field, 0.0, 0.0)


def test_compass_sources_and_stale_readings():
    imu = Compass('imu', 0.1, 0.1)
    assert imu.yaw(5.0, 0.0, 0.0, 1.0) == pytest.approx(0.9)
    mag = Compass('mag', 0.0, 0.1)
    with pytest.raises(ValueError, match='no imu/mag'):
        mag.yaw(5.0, 0.0, 0.0, 1.0)
    mag.on_field(5.0, *body_field(0.0, 0.0, 2.0))
    assert mag.yaw(5.05, 0.0, 0.0, 1.0) == pytest.approx(2.0)   # imu/data's yaw is not used
    with pytest.raises(ValueError, match='0.20 s'):
        mag.yaw(5.2, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match='not finite'):
        mag.on_field(5.3, float('inf'), 0.0, 0.0)
    for bad in [('gps', 0.0, 0.1), ('mag', 4.0, 0.1), ('mag', 0.0, 0.0)]:
        with pytest.raises(ValueError):
            Compass(*bad)


def test_odometry_takes_the_compass_yaw(robot):
    odo = WheelImuOdometry(robot['y_icr'], robot['wheel_radius'], ['l'], ['r'],
                           encoder_timeout=0.05)
    q = quaternion_from_euler(0.05, -0.02, 0.4)   # the IMU's own yaw, 0.4 rad
    odo.on_joints(0.0, ['l', 'r'], [1.0, 1.0])
    odo.on_imu(0.0, *q, yaw=1.2)
    odo.on_imu(0.1, *q, yaw=1.2)
    pose, = odo.on_joints(0.1, ['l', 'r'], [1.0, 1.0])
    assert pose.yaw == pytest.approx(1.2)
    assert (pose.roll, pose.pitch) == pytest.approx((0.05, -0.02))
