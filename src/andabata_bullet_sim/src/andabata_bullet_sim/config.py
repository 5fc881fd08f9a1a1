"""Simulator parameters: the node's, and the YAML of config/ read and checked (no rospy;
rospkg finds the files)."""
import copy
import dataclasses
import functools
import math
import os

import rospkg
import yaml

# Default files, found on first use (PEP 562 module __getattr__) the way roslaunch's $(find)
# finds them, so they resolve from the source tree (devel/) and from install/share alike.
DEFAULT_FILES = {
    'DEFAULT_SIM_CONFIG': ('andabata_bullet_sim', 'config', 'sim.yaml'),
    'WORLDS_DIR': ('andabata_bullet_sim', 'worlds'),
    'DEFAULT_WORLD': ('andabata_bullet_sim', 'worlds', 'default.yaml'),
    'DEFAULT_URDF': ('andabata_description', 'urdf', 'andabata.urdf'),
    'DEFAULT_ROBOT_CONFIG': ('andabata_description', 'config', 'robot.yaml'),
}


@functools.lru_cache(maxsize=None)
def package_path(package):
    """Directory of a catkin package on ROS_PACKAGE_PATH."""
    try:
        return rospkg.RosPack().get_path(package)
    except rospkg.ResourceNotFound:
        raise LookupError('package %s not found on ROS_PACKAGE_PATH (%r): source devel/setup.bash '
                          'or install/setup.bash first'
                          % (package, os.environ.get('ROS_PACKAGE_PATH', '')))


def default_file(name):
    """The path of DEFAULT_FILES[name]."""
    package, *parts = DEFAULT_FILES[name]
    return os.path.join(package_path(package), *parts)


def __getattr__(name):
    if name not in DEFAULT_FILES:
        raise AttributeError('module %s has no attribute %s' % (__name__, name))
    return default_file(name)


@dataclasses.dataclass
class NodeParameters:
    """The simulator node's private parameters: launch-level choices, with the code defaults its
    README lists (the tunable numbers are sim.yaml's). Files are paths, the defaults resolved."""
    world: str
    urdf: str
    robot_config: str
    sim_config: str
    mission: str                # '' or a mission file whose start overrides the world's
    real_time_factor: float     # 0: as fast as possible
    publish_labels: bool
    synchronous: bool
    seed: int
    noise: bool
    sync_timeout: float         # [s] wall; None: sim.yaml's sync.timeout
    sync_wait_for: list         # topic names
    publish_queue: int          # tcp_nodelay.advertise()'s queue_size


def node_parameters(get):
    """NodeParameters from get(name, default) (rospy.get_param); ValueError on a real-time
    factor that is negative or not finite."""
    rtf = float(get('~real_time_factor', 1.0))
    if not (rtf >= 0 and math.isfinite(rtf)):
        raise ValueError('~real_time_factor must be >= 0, got %r' % rtf)
    timeout = get('~sync_timeout', None)
    return NodeParameters(
        world=get('~world', '') or default_file('DEFAULT_WORLD'),
        urdf=get('~urdf', '') or default_file('DEFAULT_URDF'),
        robot_config=get('~robot_config', '') or default_file('DEFAULT_ROBOT_CONFIG'),
        sim_config=get('~sim_config', '') or default_file('DEFAULT_SIM_CONFIG'),
        mission=get('~mission', ''), real_time_factor=rtf,
        publish_labels=bool(get('~publish_labels', False)),
        synchronous=bool(get('~synchronous', False)), seed=int(get('~seed', 0)),
        noise=bool(get('~noise', True)),
        sync_timeout=None if timeout is None else float(timeout),
        sync_wait_for=str(get('~sync_wait_for', '')).split(),
        publish_queue=int(get('~publish_queue', 0)))


def load_yaml(path):
    with open(path) as f:
        return yaml.safe_load(f)


def load_sim_config(path=None, overrides=None):
    """sim.yaml (default: the package's) as a nested dict, with optional {section: {key: value}}
    overrides."""
    cfg = copy.deepcopy(load_yaml(path or default_file('DEFAULT_SIM_CONFIG')))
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


def load_robot_config(path=None):
    """robot.yaml's robot section (default: andabata_description's)."""
    path = path or default_file('DEFAULT_ROBOT_CONFIG')
    robot = load_yaml(path)['robot']
    for k in ('y_icr', 'v_max', 'tread_time_constant', 'wheel_radius'):
        if not isinstance(robot.get(k), (int, float)) or not math.isfinite(robot[k]):
            raise ValueError('%s: robot.%s must be a number' % (path, k))
    return robot


def load_mission_start(path):
    """The `start: {x, y, yaw}` of a mission file (metres, radians) or None without one."""
    try:
        with open(path) as f:
            m = yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError) as e:
        raise ValueError('~mission %s: %s' % (path, e))
    s = m.get('start') if isinstance(m, dict) else None
    if s is None:
        return None
    try:
        return float(s['x']), float(s['y']), float(s.get('yaw', 0.0))
    except (KeyError, TypeError, ValueError):
        raise ValueError('%s: start: must be {x, y, yaw} in metres/radians' % path)
