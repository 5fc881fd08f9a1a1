"""The default files are found through ROS_PACKAGE_PATH (devel/ or install/), not a sibling path."""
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
