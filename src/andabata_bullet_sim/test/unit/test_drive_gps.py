"""Skid-steer equations (1)-(6), the tread lag, the motor driver's rules, and the GPS model."""
import math

import numpy as np
import pytest

from andabata_bullet_sim import drive, gps
from andabata_navigation.waypoints import Geo, range_and_direction

Y_ICR, V_MAX = 0.45, 0.68


@pytest.mark.parametrize('v, w', [(0.3, 0.0), (0.3, 0.5), (0.6, 1.0), (-0.5, 0.8), (0.0, 2.0)])
def test_saturation_keeps_turning_radius(v, w):
    vl, vr = drive.tread_setpoints(v, w, Y_ICR, V_MAX)
    assert max(abs(vl), abs(vr)) <= V_MAX + 1e-12
    va, wa = drive.body_velocity(vl, vr, Y_ICR)
    if w != 0 and v != 0:
        assert va / wa == pytest.approx(v / w)
    if abs(v) + Y_ICR * abs(w) <= V_MAX:
        assert (va, wa) == pytest.approx((v, w))
    else:
        assert abs(va) + Y_ICR * abs(wa) == pytest.approx(V_MAX)


def test_first_order_treads_reach_63_percent_after_one_time_constant():
    t = drive.FirstOrderTreads(0.035, 0.005)
    for _ in range(7):
        t.step(1.0, -1.0)
    assert t.left == pytest.approx(1 - math.exp(-1), abs=1e-9)
    assert t.right == pytest.approx(-(1 - math.exp(-1)), abs=1e-9)


def local(lat, lon):
    """East/north [m] of the datum by the navigation's geodesics."""
    dist, direction = range_and_direction(Geo(36.7, -4.5), Geo(lat, lon))
    return dist * math.cos(direction), dist * math.sin(direction)


def test_commands_from_two_nodes_stop_the_robot_until_one_alone_commands():
    arbiter = drive.CommandArbiter(0.5)
    assert [arbiter.on_command(0.02 * k, '/steering') for k in range(10)] == [[]] * 10
    assert arbiter.on_command(0.2, '/teleop') == ['/steering', '/teleop']
    assert arbiter.on_command(0.22, '/steering') == ['/steering', '/teleop']
    assert arbiter.on_command(0.7, '/steering') == ['/steering', '/teleop']   # 0.5 s: still
    assert arbiter.on_command(0.72, '/steering') == []                        # /teleop gone
    assert arbiter.on_command(0.1, '/teleop') == []    # the clock went back: a new start
    with pytest.raises(ValueError, match='cmd_conflict_window'):
        drive.CommandArbiter(0.0)


def test_the_motor_driver_stops_for_two_sources_and_warns_of_non_finite_commands(flat_sim):
    sim = flat_sim()
    t, wall = [0.0], [100.0]
    driver = drive.MotorDriver(0.5, sim.command, lambda: t[0], clock=lambda: wall[0])

    def command(at, source, v, w):
        t[0] = at
        return driver.on_command(source, v, w)
    assert command(0.0, '/steering', 0.3, 0.1) == (None, None)
    assert sim.cmd == (0.3, 0.1)
    error, warning = command(0.1, '/teleop', 0.5, 0.0)
    assert error == ('cmd_vel from 2 nodes within 0.5 s (/steering, /teleop): the robot stops '
                     'until one alone commands it') and warning is None
    assert sim.cmd == (0.0, 0.0)
    assert command(0.7, '/steering', 0.3, 0.1) == (None, None)   # /teleop gone
    nan = float('nan')
    assert command(0.72, '/steering', nan, 0.1) == (
        None, 'ignoring non-finite cmd_vel (nan, 0.1); robot stops')
    assert sim.cmd == (0.0, 0.0)
    wall[0] += 4.9
    assert command(0.74, '/steering', nan, 0.1) == (None, None)  # said 4.9 s ago
    wall[0] += 0.2
    assert command(0.76, '/steering', 0.1, nan)[1].startswith('ignoring non-finite')


def test_only_the_first_commander_answers_the_clock_gate():
    driver = drive.MotorDriver(0.5, lambda v, w: True, lambda: 0.0)
    assert driver.answers_for_stack('/steering')
    assert not driver.answers_for_stack('/fault_injector')
    assert driver.answers_for_stack('/steering')


def test_gps_readings_are_where_the_navigation_puts_them():
    ideal = gps.GpsModel(36.7, -4.5, 10.0, 0.0, 0.0, 0.0, np.random.default_rng(1))
    lat, lon, alt, _ = ideal.measure(120.0, -75.0, 2.0)
    assert local(lat, lon) == pytest.approx((120.0, -75.0), abs=1e-6)
    assert alt == 12.0


def test_gps_is_quantised_to_one_metre():
    model = gps.GpsModel(36.7, -4.5, 0.0, 0.5, 1.0, 1.0, np.random.default_rng(1))
    errs = []
    for _ in range(300):
        lat, lon, _, var = model.measure(3.3, -7.6, 0.0)
        e, n = local(lat, lon)
        assert e == pytest.approx(round(e), abs=1e-6)
        assert n == pytest.approx(round(n), abs=1e-6)
        errs.append(math.hypot(e - 3.3, n - 7.6 * -1))
    assert np.mean(errs) < 1.5
    assert var == pytest.approx(0.25 + 1 / 12)
