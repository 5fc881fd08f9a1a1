import math
from types import SimpleNamespace

import pytest

from andabata_bringup.faults import (Fault, FaultSchedule, ScheduleError, apply_fault,
                                     is_motion, load_schedule, parse_schedule)

SCHEDULE = [
    {'action': 'drop', 'topic': 'scan', 'start': 10.0, 'duration': 2.0},
    {'action': 'delay', 'topic': 'imu/data', 'start': 5.0, 'duration': 1.0, 'delay': 0.3},
    {'action': 'corrupt', 'topic': 'gps/fix', 'start': 20.0, 'duration': 5.0,
     'field': 'latitude', 'value': 91.0},
    {'action': 'offset', 'topic': 'gps/fix', 'start': 22.0, 'duration': 5.0,
     'field': 'longitude', 'value': 1e-4},
    {'action': 'corrupt', 'topic': 'scan', 'start': 11.0, 'duration': 5.0,
     'field': 'ranges', 'value': 'nan'},
    {'action': 'kill', 'node': '/classifier', 'start': 30.0},
]


def test_windows_and_order():
    s = FaultSchedule(parse_schedule(SCHEDULE))
    assert s.topics() == ['gps/fix', 'imu/data', 'scan']
    assert s.for_message('scan', 9.99) == []
    # a drop wins over the corruption active at the same time
    assert [f.action for f in s.for_message('scan', 11.5)] == ['drop']
    assert [f.action for f in s.for_message('scan', 12.0)] == ['corrupt']
    assert [f.action for f in s.for_message('gps/fix', 23.0)] == ['corrupt', 'offset']
    assert s.for_message('imu/data', 6.0) == []


def test_kills_are_due_once():
    s = FaultSchedule(parse_schedule(SCHEDULE))
    assert s.due_kills(29.0) == []
    assert [f.node for f in s.due_kills(30.5)] == ['/classifier']
    assert s.due_kills(31.0) == []


def twist(vx=0.0, wz=0.0):
    return SimpleNamespace(linear=SimpleNamespace(x=vx, y=0.0, z=0.0),
                           angular=SimpleNamespace(x=0.0, y=0.0, z=wz))


def test_times_count_from_the_first_clock_by_default():
    s = load_schedule(SCHEDULE)
    assert s.start_on == '' and s.elapsed(5.0) is None
    s.on_command(3.0, twist(0.3))   # commands do not start a clock schedule
    s.on_clock(0.0)                 # nor does the zero clock before the simulator runs
    assert s.origin is None
    s.on_clock(0.02)
    s.on_clock(4.0)
    assert s.origin == 0.02 and s.elapsed(10.02) == pytest.approx(10.0)


def test_times_count_from_the_first_motion_on_start_on():
    s = load_schedule({'start_on': 'cmd_vel', 'faults': SCHEDULE})
    assert s.start_on == 'cmd_vel' and len(s.faults) == len(SCHEDULE)
    s.on_clock(0.02)
    for t, command in ((5.0, twist()), (6.0, twist(math.nan)), (0.0, twist(0.3))):
        s.on_command(t, command)    # zero, NaN, or before the clock runs: not driving yet
    assert s.origin is None and s.elapsed(7.0) is None
    s.on_command(7.3, twist(wz=-0.1))
    s.on_command(8.0, twist(0.3))
    assert s.origin == 7.3 and s.elapsed(17.3) == pytest.approx(10.0)
    assert [f.action for f in s.for_message('scan', s.elapsed(18.8))] == ['drop']


def test_motion_is_any_nonzero_velocity():
    assert not is_motion(twist()) and not is_motion(twist(math.nan))
    assert is_motion(twist(-0.1)) and is_motion(twist(wz=1e-3)) and is_motion(twist(math.inf))


def test_apply_sets_fills_and_offsets():
    msg = SimpleNamespace(latitude=36.7, longitude=-4.4, ranges=(1.0, 2.0),
                          orientation=SimpleNamespace(w=1.0), status=SimpleNamespace(status=0))
    apply_fault(msg, Fault('corrupt', 0.0, 1.0, topic='gps/fix', field='latitude', value=91.0))
    apply_fault(msg, Fault('offset', 0.0, 1.0, topic='gps/fix', field='longitude', value=0.5))
    apply_fault(msg, Fault('corrupt', 0.0, 1.0, topic='scan', field='ranges', value=math.inf))
    apply_fault(msg, Fault('corrupt', 0.0, 1.0, topic='imu', field='orientation.w', value=3.0))
    assert (msg.latitude, msg.longitude, msg.orientation.w) == (91.0, pytest.approx(-3.9), 3.0)
    assert msg.ranges == (math.inf, math.inf)
    with pytest.raises(AttributeError, match='no field'):
        apply_fault(msg, Fault('corrupt', 0.0, 1.0, topic='x', field='altitude', value=1.0))
    with pytest.raises(AttributeError, match='not a number'):
        apply_fault(msg, Fault('corrupt', 0.0, 1.0, topic='x', field='status', value=1.0))


def test_a_flood_publishes_at_its_rate_within_its_window():
    schedule = FaultSchedule(parse_schedule([
        {'action': 'flood', 'topic': 'cmd_vel', 'start': 1.0, 'duration': 1.0, 'rate': 10.0,
         'field': 'linear.x', 'value': 1.0}]))
    assert schedule.flood_topics() == ['cmd_vel'] and schedule.topics() == []
    sent = [k * 0.005 for k in range(600) if schedule.due_floods(k * 0.005)]
    assert len(sent) == 10 and sent[0] == 1.0 and sent[-1] < 2.0
    assert all(b - a >= 0.1 - 1e-9 for a, b in zip(sent, sent[1:]))
    twist = SimpleNamespace(linear=SimpleNamespace(x=0.0))
    apply_fault(twist, schedule.faults[0])
    assert twist.linear.x == 1.0


def test_rotate_turns_a_quaternion_about_the_vertical():
    q = SimpleNamespace(x=0.0, y=0.0, z=math.sin(0.15), w=math.cos(0.15))   # yaw 0.3 rad
    msg = SimpleNamespace(orientation=q, latitude=1.0)
    apply_fault(msg, Fault('rotate', 0.0, 1.0, topic='imu/data', field='orientation', value=90.0))
    yaw = 2.0 * math.atan2(q.z, q.w)
    assert yaw == pytest.approx(0.3 + math.pi / 2) and q.x == q.y == 0.0
    tilted = SimpleNamespace(x=math.sin(0.1), y=0.0, z=0.0, w=math.cos(0.1))   # roll 0.2 rad
    apply_fault(SimpleNamespace(orientation=tilted),
                Fault('rotate', 0.0, 1.0, topic='imu/data', field='orientation', value=180.0))
    # Rz(pi) * Rx(0.2): the same tilt seen from the other side, still a unit quaternion
    assert math.hypot(math.hypot(tilted.x, tilted.y), math.hypot(tilted.z, tilted.w)) == \
        pytest.approx(1.0)
    assert (tilted.x, tilted.y) == (pytest.approx(0.0), pytest.approx(math.sin(0.1)))
    with pytest.raises(AttributeError, match='not a quaternion'):
        apply_fault(msg, Fault('rotate', 0.0, 1.0, topic='x', field='latitude', value=90.0))


@pytest.mark.parametrize('schedule, text', [
    ({'action': 'drop'}, 'a list of faults'),
    ([{'action': 'explode', 'start': 1.0}], "fault 1: action 'explode'"),
    ([{'action': 'drop', 'topic': 'scan', 'start': 1.0}], 'fault 1 (drop): needs exactly'),
    ([SCHEDULE[0], {'action': 'drop', 'topic': 'scan', 'start': -1.0, 'duration': 1.0}],
     'fault 2: start must be >= 0'),
    ([{'action': 'delay', 'topic': 'scan', 'start': 1.0, 'duration': 1.0, 'delay': 'x'}],
     'fault 1: delay must be a finite number'),
    ([{'action': 'offset', 'topic': 'gps/fix', 'start': 1.0, 'duration': 1.0,
       'field': 'latitude', 'value': 'nan'}], 'fault 1: value must be a finite number'),
    ([{'action': 'kill', 'node': '', 'start': 1.0}], 'fault 1: node must be a non-empty'),
    ([{'action': 'flood', 'topic': 'cmd_vel', 'start': 1.0, 'duration': 1.0, 'rate': 0,
       'field': 'linear.x', 'value': 1.0}], 'fault 1: rate must be > 0 Hz'),
    ({'start_on': 'cmd_vel'}, 'a mapping of exactly [faults, start_on]'),
    ({'start_on': '', 'faults': SCHEDULE}, "start_on must be a topic name, got ''"),
    ({'start_on': 'cmd_vel', 'faults': [{'action': 'drop'}]}, 'fault 1 (drop): needs exactly'),
])
def test_bad_schedules_are_refused_naming_the_fault(schedule, text):
    with pytest.raises(ScheduleError, match=text.replace('(', r'\(').replace(')', r'\)')
                       .replace('[', r'\[').replace(']', r'\]')):
        load_schedule(schedule)
