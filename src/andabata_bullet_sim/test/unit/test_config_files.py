"""The default files are found through ROS_PACKAGE_PATH (devel/ or install/), not a sibling path;
the node's parameters and their defaults."""
import os

import pytest

from andabata_bullet_sim import config


def test_defaults_come_from_their_packages():
    assert config.DEFAULT_URDF == os.path.join(config.package_path('andabata_description'),
                                               'urdf', 'andabata.urdf')
    assert config.DEFAULT_ROBOT_CONFIG.endswith(os.path.join('config', 'robot.yaml'))
    for path in (config.DEFAULT_URDF, config.DEFAULT_ROBOT_CONFIG, config.DEFAULT_SIM_CONFIG,
                 config.DEFAULT_WORLD):
        assert os.path.isfile(path), path
    assert config.load_robot_config()['y_icr'] > 0


def test_a_package_that_is_not_found_says_what_to_do():
    with pytest.raises(LookupError, match='no_such_package not found on ROS_PACKAGE_PATH.*source'):
        config.package_path('no_such_package')


def test_other_names_are_still_missing_attributes():
    with pytest.raises(AttributeError):
        config.NO_SUCH_FILE  # noqa: B018


def test_a_mission_start_is_read_or_named_as_wrong(tmp_world):
    assert config.load_mission_start(tmp_world('start: {x: 1, y: -2.5, yaw: 0.5}\n')) == \
        (1.0, -2.5, 0.5)
    assert config.load_mission_start(tmp_world('waypoints: []\n')) is None
    with pytest.raises(ValueError, match='start: must be'):
        config.load_mission_start(tmp_world('start: {x: 1}\n'))
    with pytest.raises(ValueError, match='~mission'):
        config.load_mission_start(tmp_world('start: [\n'))
    with pytest.raises(ValueError, match='~mission'):
        config.load_mission_start('/nonexistent/mission.yaml')


def test_node_parameters_default_to_the_package_files_and_refuse_a_bad_real_time_factor():
    p = config.node_parameters(lambda name, default: default)
    assert (p.world, p.urdf, p.sim_config) == (config.DEFAULT_WORLD, config.DEFAULT_URDF,
                                               config.DEFAULT_SIM_CONFIG)
    assert p.robot_config == config.DEFAULT_ROBOT_CONFIG and p.mission == ''
    assert (p.real_time_factor, p.publish_labels, p.synchronous, p.seed, p.noise) == \
        (1.0, False, False, 0, True)
    assert (p.sync_timeout, p.sync_wait_for, p.publish_queue) == (None, [], 0)
    given = {'~sync_timeout': 30, '~sync_wait_for': 'points/classified traversability_map',
             '~real_time_factor': 0, '~world': '/w.yaml'}
    p = config.node_parameters(lambda name, default: given.get(name, default))
    assert (p.sync_timeout, p.sync_wait_for) == (30.0, ['points/classified', 'traversability_map'])
    assert (p.real_time_factor, p.world) == (0.0, '/w.yaml')
    for rtf in (-1.0, float('inf'), float('nan')):
        with pytest.raises(ValueError, match='real_time_factor must be >= 0'):
            config.node_parameters(lambda name, default: rtf if 'real_time' in name else default)
