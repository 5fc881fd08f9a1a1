"""The odometry's attitude filter: gyro rates fused with inclinometer and compass readings."""
import math

import numpy as np
import pytest

from andabata_navigation.odometry import (AttitudeFilter, WheelImuOdometry, euler_rates,
                                          quaternion_from_euler)

DT = 0.02  # [s] the IMU period


def test_euler_rates_level_and_rolled():
    assert euler_rates(0.0, 0.0, 0.1, 0.2, 0.3) == pytest.approx((0.1, 0.2, 0.3))
    # Rolled 90 deg: a body pitch rate turns the heading, a body yaw rate pitches the nose down.
    r, p, y = euler_rates(math.pi / 2, 0.0, 0.0, 0.2, 0.0)
    assert (r, p, y) == pytest.approx((0.0, 0.0, 0.2), abs=1e-12)
    r, p, y = euler_rates(math.pi / 2, 0.0, 0.0, 0.0, 0.2)
    assert (r, p, y) == pytest.approx((0.0, -0.2, 0.0), abs=1e-12)


def test_noise_is_cut_and_a_turn_is_followed():
    """Readings with the simulator's noise (0.5 deg roll/pitch, 1 deg yaw, gyro 0.005 rad/s)
    while the robot rocks and turns: the filtered error is several times smaller than the
    readings' and not lagging behind the motion."""
    rng = np.random.default_rng(0)
    f = AttitudeFilter(1.7, 3.5)
    raw, filt = [], []
    for k in range(3000):
        t = k * DT
        roll, pitch = 0.1 * math.sin(0.7 * t), 0.08 * math.sin(1.1 * t + 1.0)
        yaw = math.atan2(math.sin(0.3 * t), math.cos(0.3 * t))
        droll, dpitch, dyaw = 0.07 * math.cos(0.7 * t), 0.088 * math.cos(1.1 * t + 1.0), 0.3
        # body rates of those Euler rates (ZYX): inverse of euler_rates
        sr, cr, sp, cp = math.sin(roll), math.cos(roll), math.sin(pitch), math.cos(pitch)
        gyro = (droll - sp * dyaw, cr * dpitch + sr * cp * dyaw, -sr * dpitch + cr * cp * dyaw)
        gyro = tuple(np.array(gyro) + rng.normal(0, 0.005, 3))
        meas = (roll + rng.normal(0, 0.0087), pitch + rng.normal(0, 0.0087),
                yaw + rng.normal(0, 0.0175))
        out = f.update(t, *meas, gyro=gyro)
        if k > 500:
            raw.append(np.array(meas) - (roll, pitch, yaw))
            err = np.array(out) - (roll, pitch, yaw)
            err[2] = (err[2] + math.pi) % (2 * math.pi) - math.pi
            filt.append(err)
    raw, filt = np.array(raw), np.array(filt)
    raw[:, 2] = (raw[:, 2] + math.pi) % (2 * math.pi) - math.pi
    assert np.all(np.std(filt, axis=0) < np.std(raw, axis=0) / 4)
    assert np.all(np.abs(np.mean(filt, axis=0)) < 0.002)   # no lag bias while moving


def test_zero_tau_gap_and_missing_gyro_pass_the_reading_through():
    f = AttitudeFilter(0.0, 0.0)
    f.update(0.0, 0.1, 0.2, 0.3, gyro=(0.0, 0.0, 0.0))
    assert f.update(DT, 0.2, 0.1, -0.3, gyro=(1.0, 1.0, 1.0)) == pytest.approx((0.2, 0.1, -0.3))
    f = AttitudeFilter(1.7, 3.5, max_step=0.5)
    f.update(0.0, 0.0, 0.0, 0.0, gyro=(0.0, 0.0, 0.0))
    assert f.update(DT, 0.1, 0.1, 0.1, gyro=None) == (0.1, 0.1, 0.1)
    f.update(2 * DT, 0.0, 0.0, 0.0, gyro=(0.0, 0.0, 0.0))
    assert f.update(2.0, 0.3, 0.3, 0.3, gyro=(0.0, 0.0, 0.0)) == (0.3, 0.3, 0.3)  # gap: restart


def test_yaw_wraps_across_pi():
    f = AttitudeFilter(1.7, 3.5)
    f.update(0.0, 0.0, 0.0, math.pi - 0.01, gyro=(0.0, 0.0, 0.0))
    _, _, y = f.update(DT, 0.0, 0.0, -math.pi + 0.01, gyro=(0.0, 0.0, 0.0))
    assert abs(abs(y) - math.pi) < 0.011      # near +-pi, not pulled through 0


def test_bad_input_raises():
    with pytest.raises(ValueError, match='tau_yaw'):
        AttitudeFilter(1.0, -1.0)
    f = AttitudeFilter(1.0, 1.0)
    with pytest.raises(ValueError, match='gyro'):
        f.update(0.0, 0.0, 0.0, 0.0, gyro=(float('nan'), 0.0, 0.0))


def test_odometry_levels_with_the_filtered_attitude(robot):
    rng = np.random.default_rng(1)
    odo = WheelImuOdometry(robot['y_icr'], robot['wheel_radius'], ['l'], ['r'],
                           tau_roll_pitch=1.7, tau_yaw=3.5)
    rolls = []
    for k in range(500):
        odo.on_joints(k * DT, ['l', 'r'], [0.0, 0.0])
        q = quaternion_from_euler(rng.normal(0, 0.0087), rng.normal(0, 0.0087),
                                  rng.normal(0, 0.0175))
        rolls += [p.roll for p in odo.on_imu(k * DT, *q, gyro=tuple(rng.normal(0, 0.005, 3)))]
    assert np.std(rolls[100:]) < 0.0087 / 4


def test_a_jump_the_gyro_does_not_explain_is_taken_as_it_is():
    f = AttitudeFilter(1.7, 3.5, gate=0.17)
    f.update(0.0, 0.0, 0.0, 0.0, gyro=(0.0, 0.0, 0.0))
    assert f.update(DT, 0.0, 0.0, 0.5, gyro=(0.0, 0.0, 0.0)) == (0.0, 0.0, 0.5)   # 29 deg: reset
    r, p, y = f.update(2 * DT, 0.0, 0.0, 0.52, gyro=(0.0, 0.0, 0.0))             # 1 deg: filtered
    assert 0.5 < y < 0.501
    with pytest.raises(ValueError, match='gate'):
        AttitudeFilter(1.0, 1.0, gate=0.0)
    with pytest.raises(ValueError, match='gate_hold'):
        AttitudeFilter(1.0, 1.0, gate=0.17, gate_hold=-1.0)


def test_a_compass_that_flips_for_less_than_gate_hold_is_ignored_the_gyro_carries_the_yaw():
    f = AttitudeFilter(1.7, 3.5, gate=0.17, gate_hold=10.0)
    turn = 0.1   # [rad/s] the robot turns left meanwhile
    f.update(0.0, 0.0, 0.0, 0.0, gyro=(0.0, 0.0, turn))
    for k in range(1, 251):   # 5 s of a compass 90 deg off
        r, p, y = f.update(k * DT, 0.0, 0.0, k * DT * turn + math.pi / 2, gyro=(0.0, 0.0, turn))
        assert y == pytest.approx(k * DT * turn, abs=1e-9)
        assert f.outlier.since == DT and f.outlier.off == pytest.approx(math.pi / 2)
        assert f.attitude == (r, p, y)
    k += 1   # the compass is back: filtered again from the gyro's yaw
    r, p, y = f.update(k * DT, 0.0, 0.0, k * DT * turn + 0.01, gyro=(0.0, 0.0, turn))
    assert f.outlier is None and 0.0 < y - k * DT * turn < 0.01


def test_a_jump_that_lasts_gate_hold_is_taken_as_it_is():
    f = AttitudeFilter(1.7, 3.5, gate=0.17, gate_hold=0.99)
    f.update(0.0, 0.0, 0.0, 0.0, gyro=(0.0, 0.0, 0.0))
    ys = [f.update(k * DT, 0.0, 0.0, -2.0, gyro=(0.0, 0.0, 0.0))[2] for k in range(1, 53)]
    assert ys[49] == 0.0 and ys[50] == -2.0 and ys[51] == pytest.approx(-2.0)   # from 1 s on
    assert f.outlier is None


def test_the_attitude_is_that_of_the_newest_update():
    f = AttitudeFilter(1.7, 3.5)
    assert f.attitude is None and f.outlier is None
    first = f.update(0.0, 0.1, -0.2, 0.3, gyro=(0.0, 0.0, 0.0))
    assert f.attitude == first == (0.1, -0.2, 0.3)
    second = f.update(DT, 0.2, -0.2, 0.3, gyro=(0.0, 0.0, 0.0))
    assert f.attitude == second and 0.1 < second[0] < 0.2
