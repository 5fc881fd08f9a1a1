"""Odometry drift against ground truth (evaluation only: it reads ground_truth/odom).

  .venv/bin/python3 src/andabata_navigation/bench/odometry_drift.py --bag mission.bag [--out FILE]

Replays joint_states and imu/data of a recorded mission through the same core as odometry_node
(WheelImuOdometry, parameters from robot.yaml and navigation.yaml) and compares its positions,
relative to the start, with ground_truth/odom. Writes one flat JSON object:
navigation.odometry_drift_percent (final horizontal error / distance travelled),
navigation.odometry_max_drift_percent (worst horizontal error / distance), the distance [m] and
the errors [m]. If the bag holds `odom` as published, --recorded uses it instead of a replay.
"""
import argparse
import json
import os
import sys

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from andabata_navigation.odometry import WheelImuOdometry  # noqa: E402


def load_params():
    with open(os.path.join(HERE, '..', '..', 'andabata_description', 'config', 'robot.yaml')) as f:
        robot = yaml.safe_load(f)['robot']
    with open(os.path.join(HERE, '..', 'config', 'navigation.yaml')) as f:
        odo = yaml.safe_load(f)['odometry_node']
    return robot, odo


def drift(odom_t, odom_xy, truth_t, truth_xy):
    """Errors of the odometry track against the truth track, both relative to their start.

    Tracks are (times (N,), positions (N, 2)); the odometry is interpolated at the truth times
    inside its span. Returns a dict of distance [m], final and max error [m], and percents."""
    inside = (truth_t >= odom_t[0]) & (truth_t <= odom_t[-1])
    tt, txy = truth_t[inside], truth_xy[inside]
    if len(tt) < 2:
        raise ValueError('ground truth and odometry do not overlap in time')
    oxy = np.column_stack([np.interp(tt, odom_t, odom_xy[:, k]) for k in range(2)])
    err = np.hypot(*((oxy - oxy[0]) - (txy - txy[0])).T)
    dist = float(np.sum(np.hypot(*np.diff(txy, axis=0).T)))
    if dist <= 0.0:
        raise ValueError('the robot did not move')
    return {'navigation.odometry_distance_m': dist,
            'navigation.odometry_final_error_m': float(err[-1]),
            'navigation.odometry_max_error_m': float(err.max()),
            'navigation.odometry_drift_percent': 100.0 * float(err[-1]) / dist,
            'navigation.odometry_max_drift_percent': 100.0 * float(err.max()) / dist}


def read_bag(path, recorded):
    import rosbag  # only this tool needs it; the core stays free of it
    robot, p = load_params()
    odo = WheelImuOdometry(robot['y_icr'], robot['wheel_radius'], p['left_wheel_joints'],
                           p['right_wheel_joints'], p['encoder_timeout'], p['max_step'],
                           p['attitude_tau_roll_pitch'], p['attitude_tau_yaw'], p['attitude_gate'],
                           p['attitude_gate_hold'])
    o_t, o_xy, t_t, t_xy = [], [], [], []
    topics = ['ground_truth/odom', '/ground_truth/odom']
    topics += ['odom', '/odom'] if recorded else ['joint_states', '/joint_states', 'imu/data',
                                                  '/imu/data']
    with rosbag.Bag(path) as bag:
        for topic, msg, _t in bag.read_messages(topics=topics):
            topic = topic.lstrip('/')
            stamp = msg.header.stamp.to_sec()
            if topic == 'ground_truth/odom':
                t_t.append(stamp)
                t_xy.append((msg.pose.pose.position.x, msg.pose.pose.position.y))
            elif topic == 'odom':
                o_t.append(stamp)
                o_xy.append((msg.pose.pose.position.x, msg.pose.pose.position.y))
            else:
                if topic == 'joint_states':
                    poses = odo.on_joints(stamp, msg.name, msg.velocity)
                else:
                    q, w = msg.orientation, msg.angular_velocity
                    poses = odo.on_imu(stamp, q.x, q.y, q.z, q.w, gyro=(w.x, w.y, w.z))
                o_t += [p.stamp for p in poses]
                o_xy += [(p.x, p.y) for p in poses]
    if not o_t or not t_t:
        raise ValueError('%s: needs %s and ground_truth/odom' % (
            path, 'odom' if recorded else 'joint_states, imu/data'))
    return (np.array(o_t), np.array(o_xy), np.array(t_t), np.array(t_xy))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--bag', required=True, help='rosbag of a mission')
    parser.add_argument('--recorded', action='store_true',
                        help='use the bag\'s odom topic instead of replaying the encoders + IMU')
    parser.add_argument('--out', help='JSON file to write')
    args = parser.parse_args()
    result = drift(*read_bag(args.bag, args.recorded))
    text = json.dumps(result, indent=2, sort_keys=True)
    print(text)
    if args.out:
        with open(args.out, 'w') as f:
            f.write(text + '\n')


if __name__ == '__main__':
    main()
