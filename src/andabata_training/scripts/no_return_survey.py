#!/usr/bin/env python3
"""Evaluation only: where do the no-return points of a simulated run fall?

Reads ~world (the world file the simulator runs), collects ~half_turns clouds of
points/no_return and prints one line: points inside a puddle (radius + ~margin), inside a
ditch (its rectangle + ~margin), elsewhere, and the half turns with points elsewhere. Started
by launch/no_return_survey.launch; exits when done (or after ~wall_limit seconds of wall time)."""
import time

import numpy as np
import rospy
import yaml
from sensor_msgs.msg import PointCloud2

from andabata_msgs.cloud_arrays import cloud_to_array


def where(points, objects, margin):
    """'puddle' / 'ditch' / 'elsewhere' counts for a structured array of x, y."""
    puddle = np.zeros(points.shape[0], bool)
    ditch = np.zeros(points.shape[0], bool)
    for o in objects:
        if o['class'] == 'puddle':
            puddle |= np.hypot(points['x'] - o['x'], points['y'] - o['y']) <= o['radius'] + margin
        elif o['class'] == 'ditch':
            c, s = np.cos(o['yaw']), np.sin(o['yaw'])
            dx, dy = points['x'] - o['x'], points['y'] - o['y']
            ditch |= (np.abs(dx * c + dy * s) <= o['length'] / 2 + margin) & \
                (np.abs(-dx * s + dy * c) <= o['width'] / 2 + margin)
    ditch &= ~puddle
    return {'puddle': int(puddle.sum()), 'ditch': int(ditch.sum()),
            'elsewhere': int((~puddle & ~ditch).sum())}


def main():
    rospy.init_node('no_return_survey')
    world = yaml.safe_load(open(rospy.get_param('~world')))
    wanted = int(rospy.get_param('~half_turns', 30))
    margin = float(rospy.get_param('~margin', 0.3))  # m
    clouds = []
    rospy.Subscriber('points/no_return', PointCloud2, clouds.append, queue_size=20, buff_size=1 << 22)
    deadline = time.monotonic() + float(rospy.get_param('~wall_limit', 900.0))
    while len(clouds) < wanted and time.monotonic() < deadline and not rospy.is_shutdown():
        time.sleep(0.5)
    total = {'puddle': 0, 'ditch': 0, 'elsewhere': 0}
    with_elsewhere = 0
    for cloud in list(clouds):
        counts = where(cloud_to_array(cloud, required=['x', 'y']), world.get('objects', []), margin)
        for k, v in counts.items():
            total[k] += v
        with_elsewhere += counts['elsewhere'] > 0
    rospy.loginfo('no_return_survey: %s: %d half turns, NO_RETURN points in puddles %d, in ditches %d, '
                  'elsewhere %d (in %d half turns)', rospy.get_param('~world'), len(clouds), total['puddle'],
                  total['ditch'], total['elsewhere'], with_elsewhere)


if __name__ == '__main__':
    main()
