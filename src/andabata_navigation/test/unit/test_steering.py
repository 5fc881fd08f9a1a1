import math

import pytest

from andabata_navigation import steering as st
from andabata_navigation.steering import Steering, SteeringParams, saturate


@pytest.fixture
def params(nav_config):
    c = nav_config['steering_node']
    return SteeringParams(c['v_sp'], c['g'], c['map_timeout'], c['imu_timeout'],
                          c['goal_timeout'])


def driving(robot, params, now=10.0, direction=1.0):
    s = Steering(robot['y_icr'], robot['v_max'], params)
    s.set_goal(True, 0.0, now)
    s.set_direction(True, direction, now)
    return s


@pytest.mark.parametrize('v, w', [(0.3, 2.0), (0.3, -3.0), (0.6, 0.5), (-0.5, 1.5)])
def test_saturation_keeps_the_turning_radius_and_the_tread_limit(robot, v, w):
    y, vmax = robot['y_icr'], robot['v_max']
    vs, ws = saturate(v, w, y, vmax)
    assert vs / ws == pytest.approx(v / w)
    assert max(abs(vs - y * ws), abs(vs + y * ws)) == pytest.approx(vmax)


def test_no_saturation_within_limits(robot):
    assert saturate(0.3, 0.5, robot['y_icr'], robot['v_max']) == (0.3, 0.5)


def test_omega_is_g_times_heading_error(robot, params):
    s = driving(robot, params, direction=0.2)
    v, w, why = s.on_imu(10.02, 0.1)
    assert why == st.DRIVING
    assert v == pytest.approx(params.v_sp)
    assert w == pytest.approx(params.g * 0.1)


def test_large_error_is_saturated_and_wraps(robot, params):
    s = driving(robot, params, direction=math.radians(170.0))
    v, w, _ = s.on_imu(10.02, math.radians(-170.0))     # error is -20 deg, not +340
    assert w < 0
    s = driving(robot, params, direction=math.pi - 0.01)
    v, w, _ = s.on_imu(10.02, 0.0)
    y = robot['y_icr']
    assert abs(v) + y * abs(w) == pytest.approx(robot['v_max'])
    assert v / w == pytest.approx(params.v_sp / (params.g * (math.pi - 0.01)))


def test_mission_speed_overrides_v_sp(robot, params):
    s = driving(robot, params, direction=0.0)
    s.set_goal(True, 0.5, 10.0)
    assert s.on_imu(10.02, 0.0)[0] == pytest.approx(0.5)


def test_zero_without_mission(robot, params):
    s = driving(robot, params)
    s.set_goal(False, 0.0, 10.0)
    assert s.on_imu(10.02, 1.0) == (0.0, 0.0, st.STOP_NO_MISSION)


def test_zero_when_map_is_stale(robot, params):
    s = driving(robot, params)
    s.set_goal(True, 0.0, 10.0 + params.map_timeout)
    assert s.on_imu(10.0 + params.map_timeout + 0.1, 1.0)[2] == st.STOP_STALE_MAP
    s.set_direction(True, 1.0, 10.0 + params.map_timeout)
    assert s.on_imu(10.0 + params.map_timeout + 0.1, 1.0)[2] == st.DRIVING


def test_zero_on_data_from_before_the_clock_went_back(robot, params):
    # a bag played with --loop: the map, goal, heading and scan of t = 10 s are no use at 1 s
    s = driving(robot, params)
    assert s.on_imu(10.02, 1.0)[2] == st.DRIVING
    assert s.stop_reason(1.0) == st.STOP_IMU_SILENT
    s.on_imu(1.0, 1.0)
    assert s.stop_reason(1.0) == st.STOP_STALE_GOAL
    s.set_goal(True, 0.0, 1.0)
    assert s.on_imu(1.02, 1.0) == (0.0, 0.0, st.STOP_STALE_MAP)
    s.set_direction(True, 1.0, 1.0)
    assert s.on_imu(1.04, 1.0)[2] == (st.STOP_STALE_SCAN if params.near_field else st.DRIVING)


def test_zero_when_imu_silent(robot, params):
    s = driving(robot, params)
    assert s.on_imu(10.0, 1.0)[2] == st.DRIVING
    assert s.command(10.0 + params.imu_timeout + 0.01, 1.0) == (0.0, 0.0, st.STOP_IMU_SILENT)
    assert Steering(robot['y_icr'], robot['v_max'], params).command(1.0, 0.0)[2] == \
        st.STOP_IMU_SILENT


def test_zero_when_imu_data_arrives_late(robot, params):
    s = driving(robot, params)
    assert s.on_imu(10.0, 1.0, stamp=10.0 - params.imu_timeout + 0.01)[2] == st.DRIVING
    assert s.on_imu(10.0, 1.0, stamp=10.0 - params.imu_timeout - 0.01) == \
        (0.0, 0.0, st.STOP_IMU_SILENT)
    assert s.command(10.0, 1.0)[2] == st.STOP_IMU_SILENT  # and so does the watchdog


def test_zero_at_once_on_a_bad_imu_message_until_a_good_one(robot, params):
    s = driving(robot, params)
    assert s.on_imu(10.0, 1.0)[2] == st.DRIVING
    assert s.on_bad_imu(10.02) == (0.0, 0.0, st.STOP_IMU_SILENT)
    assert s.command(10.04, 1.0)[2] == st.STOP_IMU_SILENT  # the watchdog keeps it at zero
    assert s.on_imu(10.06, 1.0)[2] == st.DRIVING


def test_zero_at_once_on_a_bad_scan_with_the_near_field(robot, params):
    params.near_field = True
    s = driving(robot, params)
    s.set_near_field(10.0, 1.0, 1.0)
    assert s.on_imu(10.02, 1.0)[2] == st.DRIVING
    s.bad_scan()
    assert s.on_imu(10.04, 1.0) == (0.0, 0.0, st.STOP_STALE_SCAN)
    s.set_near_field(10.05, 1.0, 1.0)
    assert s.on_imu(10.06, 1.0)[2] == st.DRIVING


def test_zero_when_goal_stale_or_direction_invalid(robot, params):
    s = driving(robot, params)
    assert s.on_imu(10.0 + params.goal_timeout + 0.1, 1.0)[2] == st.STOP_STALE_GOAL
    s = driving(robot, params)
    s.set_direction(False, 0.0, 10.0)
    assert s.on_imu(10.02, 1.0) == (0.0, 0.0, st.STOP_NO_DIRECTION)


def test_slow_turns_scales_v_by_the_cosine_of_the_heading_error(robot, nav_config, params):
    assert nav_config['steering_node']['slow_turns'] is True
    params.slow_turns = True
    s = driving(robot, params, direction=0.5)
    v, w, reason = s.on_imu(10.01, 0.0)
    v0, w0 = saturate(params.v_sp * math.cos(0.5), params.g * 0.5, robot['y_icr'],
                      robot['v_max'])
    assert reason == st.DRIVING and v == pytest.approx(v0) and w == pytest.approx(w0)
    v, w, _ = driving(robot, params, direction=2.5).on_imu(10.01, 0.0)   # behind: turn in place
    assert v == 0.0 and w > 0.0
    v, _, _ = driving(robot, params, direction=0.0).on_imu(10.01, 0.0)   # straight on: v_sp
    assert v == pytest.approx(params.v_sp)


def test_turn_mode_turns_in_place_and_reverse_backs_up_rear_first(robot, params):
    s = driving(robot, params, direction=1.0)
    s.set_direction(True, 1.0, 10.0, st.MODE_TURN)
    v, w, why = s.on_imu(10.02, 0.0)
    assert why == st.DRIVING and v == 0.0 and w > 0.0
    # back up toward the west while heading east: straight back, no turn
    s.set_direction(True, math.pi, 10.0, st.MODE_REVERSE)
    v, w, _ = s.on_imu(10.04, 0.0)
    assert v == pytest.approx(-params.v_sp) and w == pytest.approx(0.0, abs=1e-9)
    # an unknown mode is driven as DRIVE by the core; the node stops on it (steering_node)
    s.set_direction(True, 0.0, 10.0, 7)
    assert s.mode == st.MODE_DRIVE
