"""run_mission's runner without a master: options, what is checked before anything starts,
the launch arguments and the outcome rules it derives from them."""
import os

import pytest
import rospkg

from andabata_bringup import mission_runner
from andabata_bringup.mission_spec import InputError

BRINGUP = rospkg.RosPack().get_path('andabata_bringup')
WORLD = os.path.join(BRINGUP, 'test', 'worlds', 'rock.yaml')
MISSION = os.path.join(BRINGUP, 'test', 'missions', 'straight_10m.yaml')


def args(tmp_path, *extra):
    return mission_runner.parse_args(['--world', WORLD, '--mission', MISSION,
                                      '--out', str(tmp_path / 'out')] + list(extra))


def test_defaults_are_the_shipped_world_mission_and_config():
    a = mission_runner.parse_args([])
    assert a.world.endswith(os.path.join('andabata_bullet_sim', 'worlds', 'default.yaml'))
    assert a.mission == os.path.join(BRINGUP, 'missions', 'three_waypoints.yaml')
    assert a.config == os.path.join(BRINGUP, 'config', 'mission.yaml')
    assert (a.seed, a.rtf, a.sync, a.record, a.launch_args) == ('0', '1', False, False, [])


def test_validate_reads_the_spec_and_the_launch_file(tmp_path):
    spec, world, config, launch = mission_runner.validate(
        args(tmp_path, '--seed', '340', '--rtf', '0', 'publish_labels:=true'))
    assert (spec.seed, spec.rtf, spec.extra) == (340, 0.0, ['publish_labels:=true'])
    assert spec.world_file == WORLD and spec.mission_file == MISSION
    assert len(spec.waypoints) >= 1 and 'limits' in config
    assert launch == os.path.join(BRINGUP, 'launch', 'mission.launch')


@pytest.mark.parametrize('extra, words', [
    (['--seed', '-1'], 'seed'),
    (['--time-limit', '0'], '--time-limit'),
    (['--cloud-stride', '0'], '--cloud-stride'),
    (['--playback', '/nonexistent.bag'], 'bag not found'),
    (['--config', '/nonexistent.yaml'], 'config file not found'),
    (['world:=x.yaml'], 'set by run_mission'),
    (['no_such_arg:=1'], 'no_such_arg'),
])
def test_bad_input_is_named_before_anything_starts(tmp_path, extra, words):
    with pytest.raises(InputError, match=words):
        mission_runner.validate(args(tmp_path, *extra))


def test_run_returns_the_input_status_and_starts_nothing(tmp_path, capsys):
    a = mission_runner.parse_args(['--world', str(tmp_path / 'none.yaml'),
                                   '--out', str(tmp_path / 'out')])
    assert mission_runner.run(a) == mission_runner.EXIT_INPUT
    assert 'world file not found' in capsys.readouterr().err
    assert not (tmp_path / 'out').exists()


def test_launch_arguments_of_a_simulated_and_a_played_back_mission(tmp_path):
    a = args(tmp_path, '--seed', '7', '--rtf', '2', '--sync', '--record', 'faults:=x.yaml')
    spec = mission_runner.validate(a)[0]
    assert mission_runner.launch_arguments(spec, a) == [
        'world:=%s' % WORLD, 'mission:=%s' % MISSION, 'seed:=7', 'real_time_factor:=2',
        'out:=%s' % (tmp_path / 'out'), 'record:=true', 'synchronous:=true', 'faults:=x.yaml']
    bag = tmp_path / 'run.bag'
    bag.write_bytes(b'')
    a = args(tmp_path, '--playback', str(bag), '--rtf', '0')
    spec = mission_runner.validate(a)[0]
    assert mission_runner.launch_arguments(spec, a) == [
        'bag:=%s' % bag, 'world:=%s' % WORLD, 'mission:=%s' % MISSION, 'rate:=1']
    assert mission_runner.launch_file_of(a) == os.path.join(BRINGUP, 'launch', 'playback.launch')


def test_limits_follow_the_config_and_the_options(tmp_path):
    a = args(tmp_path)
    spec, _, config, _ = mission_runner.validate(a)
    lim = mission_runner.mission_limits(a, spec, config)
    assert lim.time_limit > config['limits']['time_limit_margin']
    assert lim.stop_on_collision == config['limits']['stop_on_collision'] and lim.judge
    a = args(tmp_path, '--time-limit', '42', '--keep-going')
    lim = mission_runner.mission_limits(a, spec, config)
    assert lim.time_limit == 42.0 and not lim.stop_on_collision
