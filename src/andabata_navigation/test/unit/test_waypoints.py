import math

import pytest

from andabata_navigation.waypoints import (Geo, Mission, MissionError, ProgressMonitor,
                                           check_radius_and_speed, geo_goal, geo_to_local,
                                           goal_from_offset, local_to_geo, parse_mission_file,
                                           range_and_direction, resolve_waypoints,
                                           transform_point)

DATUM = Geo(36.7213, -4.4214)   # any datum; the navigator's comes from a parameter


def test_local_waypoint_round_trip_with_geodesics():
    for east, north in [(20.0, 0.0), (0.0, 35.0), (-12.0, -7.5), (100.0, 250.0)]:
        g = local_to_geo(DATUM, east, north)
        dist, direction = range_and_direction(DATUM, g)
        assert dist == pytest.approx(math.hypot(east, north), abs=1e-6)
        assert direction == pytest.approx(math.atan2(north, east), abs=1e-9)


def test_geo_to_local_inverts_local_to_geo():
    for east, north in [(20.0, 0.0), (0.0, -35.0), (-12.0, -7.5), (100.0, 250.0), (0.0, 0.0)]:
        assert geo_to_local(DATUM, local_to_geo(DATUM, east, north)) == \
            pytest.approx((east, north), abs=1e-6)


def test_goal_direction_is_ccw_from_east():
    assert range_and_direction(DATUM, local_to_geo(DATUM, 0.0, 10.0))[1] == \
        pytest.approx(math.pi / 2)
    assert range_and_direction(DATUM, local_to_geo(DATUM, 10.0, 0.0))[1] == \
        pytest.approx(0.0, abs=1e-9)


def test_direction_west_wraps():
    d = range_and_direction(DATUM, local_to_geo(DATUM, -10.0, -0.01))[1]
    assert abs(abs(d) - math.pi) < 1e-2


def test_mission_switches_within_the_proximity_radius():
    wps = [local_to_geo(DATUM, 0.0, 20.0), local_to_geo(DATUM, 20.0, 20.0)]
    m = Mission(wps, 3.0)
    d, _ = m.update(DATUM)
    assert m.index == 0 and d == pytest.approx(20.0, abs=1e-6)
    m.update(local_to_geo(DATUM, 0.0, 17.5))     # 2.5 m from waypoint 1
    assert m.index == 1
    assert m.distance == pytest.approx(math.hypot(20.0, 2.5), abs=1e-3)
    m.update(local_to_geo(DATUM, 18.0, 19.0))
    assert m.finished and math.isnan(m.distance)


@pytest.mark.parametrize('lat, lon', [(91.0, -4.4214), (float('nan'), -4.4214),
                                      (36.7, float('inf')), (36.7, 181.0)])
def test_impossible_fix_reaches_nothing(lat, lon):
    # Found by fuzzing: a latitude of 91 deg gave a NaN distance, which passed the proximity
    # test and finished the mission with the robot 39 m from its waypoint.
    m = Mission([local_to_geo(DATUM, 0.0, 20.0), local_to_geo(DATUM, 20.0, 20.0)], 3.0)
    with pytest.raises(MissionError, match='GPS fix'):
        m.update(Geo(lat, lon))
    assert m.index == 0 and not m.finished


def test_resolve_rejects_naming_the_entry():
    good = ('local', 0.0, 0.0, 5.0, 5.0)
    with pytest.raises(MissionError, match='empty'):
        resolve_waypoints([], DATUM)
    with pytest.raises(MissionError, match='waypoint 2: latitude 95'):
        resolve_waypoints([good, ('geo', 95.0, 0.0, 0, 0)], DATUM)
    with pytest.raises(MissionError, match='waypoint 3: longitude'):
        resolve_waypoints([good, good, ('geo', 10.0, 200.0, 0, 0)], DATUM)
    with pytest.raises(MissionError, match='waypoint 1: east/north must be finite'):
        resolve_waypoints([('local', 0, 0, float('nan'), 1.0)], DATUM)
    with pytest.raises(MissionError, match='waypoint 1: unknown frame'):
        resolve_waypoints([('polar', 0, 0, 1.0, 1.0)], DATUM)
    with pytest.raises(MissionError, match='no datum'):
        resolve_waypoints([good], None)


def test_radius_and_speed():
    assert check_radius_and_speed(0.0, 0.0, 3.0, 0.3, 0.68) == (3.0, 0.3)
    assert check_radius_and_speed(5.0, 0.4, 3.0, 0.3, 0.68) == (5.0, 0.4)
    with pytest.raises(MissionError, match='proximity_radius -1'):
        check_radius_and_speed(-1.0, 0.0, 3.0, 0.3, 0.68)
    with pytest.raises(MissionError, match='exceeds v_max'):
        check_radius_and_speed(3.0, 0.9, 3.0, 0.3, 0.68)
    with pytest.raises(MissionError, match='speed'):
        check_radius_and_speed(3.0, -0.1, 3.0, 0.3, 0.68)


def test_parse_mission_file():
    entries, r, v, ignored = parse_mission_file(
        {'waypoints': [{'east': 1, 'north': 2}, {'latitude': 36.7, 'longitude': -4.4}],
         'proximity_radius': 2.5, 'start': {'x': 0, 'y': 0}})
    assert entries == [('local', 0.0, 0.0, 1.0, 2.0), ('geo', 36.7, -4.4, 0.0, 0.0)]
    assert (r, v, ignored) == (2.5, 0.0, ['start'])
    with pytest.raises(MissionError, match='waypoint 2: needs exactly'):
        parse_mission_file({'waypoints': [{'east': 1, 'north': 2}, {'east': 1}]})
    with pytest.raises(MissionError, match='waypoint 1 east must be a finite number'):
        parse_mission_file({'waypoints': [{'east': 'far', 'north': 2}]})
    with pytest.raises(MissionError, match='waypoint 1 north'):
        parse_mission_file({'waypoints': [{'east': 1.0, 'north': True}]})
    with pytest.raises(MissionError, match='empty'):
        parse_mission_file({'waypoints': []})
    with pytest.raises(MissionError, match='"waypoints"'):
        parse_mission_file([1, 2])
    with pytest.raises(MissionError, match='speed'):
        parse_mission_file({'waypoints': [{'east': 1, 'north': 2}], 'speed': 'fast'})


def test_goal_from_offset_is_that_far_and_that_way_from_the_fix():
    fix = local_to_geo(DATUM, 30.0, -12.0)
    for east, north in [(10.0, 0.0), (-3.0, 4.0), (0.0, -250.0)]:
        dist, direction = range_and_direction(fix, goal_from_offset(fix, east, north))
        assert dist == pytest.approx(math.hypot(east, north), abs=1e-6)
        assert direction == pytest.approx(math.atan2(north, east), abs=1e-9)


@pytest.mark.parametrize('fix, east, north, text', [
    (Geo(91.0, 0.0), 1.0, 1.0, 'GPS fix'),
    (DATUM, float('nan'), 1.0, 'finite'),
    (DATUM, 2e5, 0.0, 'more than 100 km')])
def test_goal_from_offset_rejects(fix, east, north, text):
    with pytest.raises(MissionError, match=text):
        goal_from_offset(fix, east, north)


def test_transform_point():
    s = math.sqrt(0.5)
    # 90 deg about z: x -> y, then moved by (1, 2, 3)
    assert transform_point((1.0, 2.0, 3.0), (0.0, 0.0, s, s), (1.0, 0.0, 0.0)) == \
        pytest.approx((1.0, 3.0, 3.0))
    # 90 deg about x: y -> z
    assert transform_point((0.0, 0.0, 0.0), (s, 0.0, 0.0, s), (0.0, 2.0, 0.0)) == \
        pytest.approx((0.0, 0.0, 2.0))
    assert transform_point((0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (1.0, 2.0, 3.0)) == \
        pytest.approx((1.5, 2.0, 3.0))


def test_geo_goal():
    assert geo_goal(True, 36.7, -4.4) == Geo(36.7, -4.4)
    with pytest.raises(MissionError, match='NO_FIX'):
        geo_goal(False, 36.7, -4.4)
    with pytest.raises(MissionError, match='goal: latitude 95'):
        geo_goal(True, 95.0, -4.4)
    with pytest.raises(MissionError, match='finite'):
        geo_goal(True, float('nan'), -4.4)


def test_progress_monitor_flags_a_mission_that_stops_getting_closer():
    p = ProgressMonitor(window=90.0, min_progress=1.0)
    assert p.update(0.0, 0, 20.0) is None
    assert p.update(50.0, 0, 18.5) is None          # 1.5 m closer: progress, clock restarts
    assert p.update(100.0, 0, 18.0) is None         # 0.5 m is not enough, but only 50 s
    assert p.update(139.0, 0, 25.0) is None         # a detour: farther, still within 90 s
    assert p.update(141.0, 0, 17.9) == pytest.approx(91.0)   # 0.6 m below best: not progress
    assert p.update(150.0, 1, 40.0) is None         # next waypoint: starts afresh
    assert p.update(230.0, 1, 39.5) is None
    assert p.update(241.0, 1, 39.5) == pytest.approx(91.0)


def test_progress_monitor_off_and_bad_values():
    p = ProgressMonitor(window=0.0, min_progress=1.0)
    assert p.update(0.0, 0, 5.0) is None and p.update(1e6, 0, 5.0) is None
    assert ProgressMonitor(10.0, 1.0).update(0.0, 0, float('nan')) is None
    with pytest.raises(ValueError, match='window'):
        ProgressMonitor(-1.0, 1.0)
    with pytest.raises(ValueError, match='distance'):
        ProgressMonitor(10.0, 0.0)
