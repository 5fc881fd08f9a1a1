import math

import pytest

from andabata_navigation.odometry import (DeadReckoning, body_twist, check_unit_quaternion,
                                          euler_from_quaternion, quaternion_from_euler,
                                          treads_from_joints)


def test_equations_1_and_2(robot):
    v, w = body_twist(0.2, 0.4, robot['y_icr'])
    assert v == pytest.approx(0.3)
    assert w == pytest.approx(0.2 / (2 * robot['y_icr']))


def test_treads_from_joints(robot):
    names = ['fl', 'rl', 'fr', 'rr', 'laser_rotation']
    vel = [2.0, 4.0, 1.0, 1.0, 30.0]
    vl, vr = treads_from_joints(names, vel, ['fl', 'rl'], ['fr', 'rr'], robot['wheel_radius'])
    assert vl == pytest.approx(3.0 * robot['wheel_radius'])
    assert vr == pytest.approx(1.0 * robot['wheel_radius'])
    with pytest.raises(ValueError, match="'xx' not in joint_states"):
        treads_from_joints(names, vel, ['xx'], ['fr'], 0.1)
    with pytest.raises(ValueError, match='velocities'):
        treads_from_joints(names, vel[:2], ['fl'], ['fr'], 0.1)
    with pytest.raises(ValueError, match='nan'):
        treads_from_joints(['a', 'b'], [float('nan'), 1.0], ['a'], ['b'], 0.1)


def test_quaternion_round_trip():
    for rpy in [(0.1, -0.2, 2.5), (0.0, 0.0, -3.0), (-0.3, 0.4, 0.0)]:
        q = quaternion_from_euler(*rpy)
        assert euler_from_quaternion(*q) == pytest.approx(rpy)


def test_euler_angles_are_rep_103_roll_pitch_yaw():
    # R = Rz(yaw) Ry(pitch) Rx(roll), and the quaternion's own rotation of the x axis
    roll, pitch, yaw = 0.2, -0.3, 2.0
    x, y, z, w = quaternion_from_euler(roll, pitch, yaw)
    forward = (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y))
    assert forward == pytest.approx((math.cos(yaw) * math.cos(pitch),
                                     math.sin(yaw) * math.cos(pitch), -math.sin(pitch)))
    assert quaternion_from_euler(0.0, 0.0, 0.5) == pytest.approx(
        (0.0, 0.0, math.sin(0.25), math.cos(0.25)))
    assert quaternion_from_euler(0.5, 0.0, 0.0) == pytest.approx(
        (math.sin(0.25), 0.0, 0.0, math.cos(0.25)))
    # a quaternion off unit length (within check_unit_quaternion's tolerance) reads the same
    assert euler_from_quaternion(1.004 * x, 1.004 * y, 1.004 * z, 1.004 * w) == pytest.approx(
        (roll, pitch, yaw))
    with pytest.raises(ValueError):
        euler_from_quaternion(0.0, 0.0, 0.0, 0.0)


def test_straight_line_north_east_and_up_a_slope(robot):
    dr = DeadReckoning(robot['y_icr'])
    dr.set_treads(0.3, 0.3)
    yaw, pitch = math.radians(30.0), math.radians(-10.0)   # nose up 10 deg
    for k in range(501):
        p = dr.update(k * 0.02, 0.0, pitch, yaw)
    dist = 0.3 * 10.0
    assert p.x == pytest.approx(dist * math.cos(pitch) * math.cos(yaw), rel=1e-6)
    assert p.y == pytest.approx(dist * math.cos(pitch) * math.sin(yaw), rel=1e-6)
    assert p.z == pytest.approx(dist * math.sin(-pitch), rel=1e-6)
    assert p.v == pytest.approx(0.3)


def test_circle_from_compass_heading_closes(robot):
    dr = DeadReckoning(robot['y_icr'])
    v, w = 0.3, 0.2
    dr.set_treads(v - robot['y_icr'] * w, v + robot['y_icr'] * w)   # eqs. 3-4
    period = 2 * math.pi / w
    steps = int(round(period / 0.02))
    for k in range(steps + 1):
        t = k * period / steps
        p = dr.update(t, 0.0, 0.0, math.atan2(math.sin(w * t), math.cos(w * t)))
    assert math.hypot(p.x, p.y) < 1e-3          # back at the start
    assert p.omega == pytest.approx(w)


def test_backwards_stamp_and_nan_raise(robot):
    dr = DeadReckoning(robot['y_icr'])
    dr.update(1.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match='back'):
        dr.update(0.5, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match='yaw'):
        dr.update(1.5, 0.0, 0.0, float('nan'))


def test_long_gap_is_not_integrated(robot):
    dr = DeadReckoning(robot['y_icr'], max_step=0.5)
    dr.set_treads(0.3, 0.3)
    dr.update(0.0, 0.0, 0.0, 0.0)
    p = dr.update(5.0, 0.0, 0.0, 0.0)
    assert p.x == 0.0


def test_wheel_imu_odometry_like_the_node(robot):
    from andabata_navigation.odometry import WheelImuOdometry, quaternion_from_euler
    odo = WheelImuOdometry(robot['y_icr'], robot['wheel_radius'], ['l'], ['r'],
                           encoder_timeout=0.5)
    q = quaternion_from_euler(0.0, 0.0, math.pi / 2)      # heading north
    assert odo.on_joints(0.0, ['laser_rotation'], [10.0]) == []
    w = 0.3 / robot['wheel_radius']                        # wheel speed for 0.3 m/s
    for k in range(51):
        assert odo.on_joints(k * 0.02, ['l', 'r'], [w, w]) == []
        poses = odo.on_imu(k * 0.02, *q)                   # its encoders came first
        assert [p.stamp for p in poses] == [k * 0.02]
    p = poses[0]
    assert not odo.stale
    assert p.y == pytest.approx(0.3 * 1.0, rel=1e-6)
    assert abs(p.x) < 1e-9
    y = p.y
    poses = []
    for k in range(51, 126):                               # encoders stop arriving: each
        poses += odo.on_imu(k * 0.02, *q)                  # update waits encoder_timeout
    assert [p.stamp for p in poses] == pytest.approx([k * 0.02 for k in range(51, 101)])
    assert odo.stale
    assert poses[-1].y < y + 0.3 * 0.5 + 1e-6              # at most encoder_timeout of motion
    with pytest.raises(ValueError, match='unit quaternion'):
        odo.on_imu(3.0, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match='back'):
        odo.on_imu(2.0, *q)
    with pytest.raises(ValueError, match="'r' not in joint_states"):
        odo.on_joints(3.0, ['l'], [1.0])


def test_imu_updates_wait_for_their_encoders(robot):
    """A stalled joint_states thread: the IMU updates wait, then move with the encoders' speed."""
    from andabata_navigation.odometry import WheelImuOdometry, quaternion_from_euler
    odo = WheelImuOdometry(robot['y_icr'], robot['wheel_radius'], ['l'], ['r'],
                           encoder_timeout=0.5)
    q = quaternion_from_euler(0.0, 0.0, 0.0)
    w = 0.3 / robot['wheel_radius']
    assert odo.on_joints(0.0, ['l', 'r'], [w, w]) == []
    assert len(odo.on_imu(0.0, *q)) == 1
    for k in range(1, 21):                                 # 0.4 s of IMU, no encoders
        assert odo.on_imu(k * 0.02, *q) == []
    poses = odo.on_joints(0.4, ['l', 'r'], [w, w])         # they come late
    assert [p.stamp for p in poses] == [pytest.approx(k * 0.02) for k in range(1, 21)]
    assert not odo.stale
    assert poses[-1].x == pytest.approx(0.3 * 0.4, rel=1e-6)


def test_only_finite_unit_quaternions_are_orientations():
    check_unit_quaternion(*quaternion_from_euler(0.1, -0.2, 2.0))
    for q in ((0.0, 0.0, 0.0, 2.0), (0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, math.nan),
              (math.inf, 0.0, 0.0, 1.0)):
        with pytest.raises(ValueError, match='not a unit quaternion'):
            check_unit_quaternion(*q)
