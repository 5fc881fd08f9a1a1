"""Simulator parameters: read and check the YAML of config/ (no ROS)."""
import copy
import math
import os

import yaml

PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_SIM_CONFIG = os.path.join(PACKAGE_DIR, 'config', 'sim.yaml')
WORLDS_DIR = os.path.join(PACKAGE_DIR, 'worlds')
DEFAULT_WORLD = os.path.join(WORLDS_DIR, 'default.yaml')
BRINGUP_DIR = os.path.join(os.path.dirname(PACKAGE_DIR), 'andabata_bringup')
DEFAULT_URDF = os.path.join(BRINGUP_DIR, 'urdf', 'andabata.urdf')
DEFAULT_ROBOT_CONFIG = os.path.join(BRINGUP_DIR, 'config', 'robot.yaml')


def load_yaml(path):
    with open(path) as f:
        return yaml.safe_load(f)


def load_sim_config(path=DEFAULT_SIM_CONFIG, overrides=None):
    """sim.yaml as a nested dict, with optional {section: {key: value}} overrides."""
    cfg = copy.deepcopy(load_yaml(path))
    for section, values in (overrides or {}).items():
        cfg.setdefault(section, {}).update(values)
    rate = cfg['physics']['rate']
    for section in ('clock', 'joint_states', 'imu', 'gps', 'ground_truth'):  # not the laser's
        keys = ['rate'] + (['collision_rate'] if section == 'ground_truth' else [])
        for k in keys:
            r = cfg[section][k]
            if r <= 0 or abs(rate / r - round(rate / r)) > 1e-9:
                raise ValueError('%s.%s = %r Hz must divide physics.rate = %r Hz'
                                 % (section, k, r, rate))
    # The core's read-ahead must stop short of a synchronous hold: steps are not taken back.
    ahead, run_on_steps = cfg['process']['steps_ahead'], round(cfg['sync']['run_on'] * rate)
    if not (isinstance(ahead, int) and 1 <= ahead < run_on_steps):
        raise ValueError('process.steps_ahead = %r must be an integer >= 1 and below sync.run_on '
                         '(%d steps)' % (ahead, run_on_steps))
    # The 50 Hz nodes answer each IMU message: a shorter lag would hold the clock at every one.
    lag, imu_period = cfg['sync']['max_lag'], 1.0 / cfg['imu']['rate']
    if not lag >= 2 * imu_period:
        raise ValueError('sync.max_lag = %r s must be at least two IMU periods (%g s)'
                         % (lag, 2 * imu_period))
    return cfg


def load_robot_config(path=DEFAULT_ROBOT_CONFIG):
    robot = load_yaml(path)['robot']
    for k in ('y_icr', 'v_max', 'tread_time_constant', 'wheel_radius'):
        if not isinstance(robot.get(k), (int, float)) or not math.isfinite(robot[k]):
            raise ValueError('%s: robot.%s must be a number' % (path, k))
    return robot
