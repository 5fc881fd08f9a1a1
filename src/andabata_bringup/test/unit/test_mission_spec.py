import math

import numpy as np
import pytest

from andabata_bringup import mission_spec
from andabata_bringup.mission_spec import InputError

DATUM = (36.7153, -4.4785)


def write(tmp_path, text, name='m.yaml'):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_local_and_geographic_waypoints(tmp_path):
    from geographiclib.geodesic import Geodesic
    g = Geodesic.WGS84.Direct(DATUM[0], DATUM[1], 45.0, 100.0)
    path = write(tmp_path, 'waypoints:\n  - {east: 10, north: -5}\n'
                 '  - {latitude: %.10f, longitude: %.10f}\nproximity_radius: 2.5\n'
                 'speed: 0.4\nstart: {x: 1, y: 2, yaw: 0.5}\n' % (g['lat2'], g['lon2']))
    wps, radius, speed, start = mission_spec.load_mission(path, DATUM)
    assert wps[0].tolist() == [10.0, -5.0]
    assert wps[1] == pytest.approx([100 / math.sqrt(2)] * 2, abs=1e-3)
    assert (radius, speed, start) == (2.5, 0.4, (1.0, 2.0, 0.5))


def test_defaults(tmp_path):
    wps, radius, speed, start = mission_spec.load_mission(
        write(tmp_path, 'waypoints: [{east: 1, north: 2}]\n'))
    assert np.array_equal(wps, [[1.0, 2.0]]) and radius == 3.0 and speed == 0.3 and start is None


@pytest.mark.parametrize('text, words', [
    ('waypoints: []\n', 'empty'),
    ('points: [{east: 1, north: 2}]\n', 'waypoints'),
    ('waypoints: [{east: 1}]\n', 'waypoint 1'),
    ('waypoints: [{east: 1, north: 2}, {east: x, north: 2}]\n', 'waypoint 2 east'),
    ('waypoints: [{east: 1, north: 2}]\nproximity_radius: -1\n', 'proximity_radius'),
    ('waypoints: [{latitude: 95, longitude: 0}]\n', 'out of range'),
    ('waypoints: [{east: 1, north: 2}]\nstart: {x: 1}\n', 'start'),
    ('waypoints: [{east: 1, north: 2}\n', 'YAML'),
])
def test_bad_mission_files_name_the_problem(tmp_path, text, words):
    with pytest.raises(InputError) as err:
        mission_spec.load_mission(write(tmp_path, text), DATUM)
    assert words in str(err.value)


def test_geographic_waypoint_needs_a_datum(tmp_path):
    with pytest.raises(InputError, match='datum'):
        mission_spec.load_mission(write(tmp_path, 'waypoints: [{latitude: 1, longitude: 2}]\n'))


def test_missing_mission_file(tmp_path):
    with pytest.raises(InputError, match='not found: .*nope.yaml'):
        mission_spec.load_mission(str(tmp_path / 'nope.yaml'))


def test_arguments():
    assert mission_spec.check_rtf('0') == 0.0 and mission_spec.check_rtf('4') == 4.0
    assert mission_spec.check_seed('7') == 7
    for bad in ('-1', 'fast', 'nan', 'inf'):
        with pytest.raises(InputError, match='--rtf'):
            mission_spec.check_rtf(bad)
    for bad in ('-1', '1.5', 'x'):
        with pytest.raises(InputError, match='--seed'):
            mission_spec.check_seed(bad)


def test_out_dir(tmp_path):
    f = tmp_path / 'file'
    f.write_text('x')
    with pytest.raises(InputError, match='not a folder'):
        mission_spec.check_out_dir(str(f))
    assert mission_spec.check_out_dir(str(tmp_path / 'new' / 'dir'))


def test_launch_arguments(tmp_path):
    launch = write(tmp_path, '<launch>\n  <arg name="world"/>\n  <arg name="record" default="0"/>'
                   '\n  <group><arg name="inner"/></group>\n</launch>\n', 'x.launch')
    declared = mission_spec.declared_args(launch)
    assert declared == {'world', 'record'}
    assert mission_spec.check_launch_args(['record:=true'], declared, ('world',)) == \
        ['record:=true']
    with pytest.raises(InputError, match="unknown launch argument 'inner'"):
        mission_spec.check_launch_args(['inner:=1'], declared, ())
    with pytest.raises(InputError, match='set by run_mission'):
        mission_spec.check_launch_args(['world:=a'], declared, ('world',))
    with pytest.raises(InputError, match='name:=value'):
        mission_spec.check_launch_args(['record'], declared, ())


def test_waypoint_outside_the_world_or_inside_an_obstacle_is_refused():
    from andabata_bringup.world_view import Obstacle, WorldView, circle
    world = WorldView(extent=(-20.0, 20.0, -15.0, 15.0),
                      obstacles=[Obstacle('rock', circle(5.0, 0.0, 1.0)),
                                 Obstacle('puddle', circle(-5.0, 0.0, 1.0))])
    mission_spec.check_waypoints_in_world(np.array([[0.0, 0.0], [-5.0, 0.0]]), world, 'm.yaml')
    with pytest.raises(InputError, match=r'waypoint 2 \(25.00, 0.00\) is outside the world'):
        mission_spec.check_waypoints_in_world(np.array([[0.0, 0.0], [25.0, 0.0]]), world)
    with pytest.raises(InputError, match=r'm.yaml: waypoint 1 .* inside an obstacle \(rock\)'):
        mission_spec.check_waypoints_in_world(np.array([[5.2, 0.1]]), world, 'm.yaml')
