#!/usr/bin/env python3
"""Odometry drift on a short simulated mission (evaluation only: reads ground_truth/odom).

Run by bench/odometry_drift.launch (simulator + navigation.launch + send_mission + this node):

  roslaunch src/andabata_navigation/bench/odometry_drift.launch out:=$PWD/results/drift.json

Stands in for perception, one classified cloud every t_s of sim time: an oracle that labels a
0.25 m grid of ground points within 12 m of the robot nontraversable inside the footprints of
the world file's obstacles (rocks, trees, grass, fences, barriers, ditches, boxes, cylinders;
puddles return nothing) and traversable elsewhere. The points are placed around the true robot
position and shifted into odom by the current odometry error, as a real levelled scan would be.
Records `odom`, `ground_truth/odom` (and what ground_truth/collisions says was touched) and,
when the mission's result arrives, writes the drift JSON of odometry_drift.drift() and exits
(the launch ends with it).
"""
import json
import math
import os
import sys
import threading

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header
from visualization_msgs.msg import Marker

from andabata_msgs.cloud_arrays import classified_cloud
from andabata_msgs.msg import FollowWaypointsActionResult, PointLabel

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from odometry_drift import drift  # noqa: E402


MARGIN = 0.15   # [m] added around every footprint (the points of a real scan hit its sides)


def _in_rect(px, py, x, y, length, width, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    u = (px - x) * c + (py - y) * s
    v = -(px - x) * s + (py - y) * c
    return (np.abs(u) <= length / 2 + MARGIN) & (np.abs(v) <= width / 2 + MARGIN)


def _near_polyline(px, py, points, half_width):
    hit = np.zeros(px.shape, bool)
    for (x0, y0), (x1, y1) in zip(points[:-1], points[1:]):
        dx, dy = x1 - x0, y1 - y0
        t = np.clip(((px - x0) * dx + (py - y0) * dy) / max(dx * dx + dy * dy, 1e-12), 0, 1)
        hit |= np.hypot(px - x0 - t * dx, py - y0 - t * dy) <= half_width + MARGIN
    return hit


def oracle_labels(objects, px, py):
    """(labels, keep) for world points: obstacles nontraversable, puddles without returns."""
    bad = np.zeros(px.shape, bool)
    keep = np.ones(px.shape, bool)
    for o in objects:
        cls = o['class']
        if cls in ('rock', 'box'):
            bad |= _in_rect(px, py, o['x'], o['y'], o['size'][0], o['size'][1], o.get('yaw', 0))
        elif cls == 'ditch':
            bad |= _in_rect(px, py, o['x'], o['y'], o['length'], o['width'], o.get('yaw', 0))
        elif cls in ('tree', 'grass', 'cylinder', 'puddle'):
            r = o.get('trunk_radius', o.get('radius', 0.2))
            inside = np.hypot(px - o['x'], py - o['y']) <= r + (0 if cls == 'puddle' else MARGIN)
            if cls == 'puddle':
                keep &= ~inside
            else:
                bad |= inside
        elif cls in ('fence', 'barrier'):
            bad |= _near_polyline(px, py, o['points'], o.get('thickness', 0.1) / 2)
    labels = np.where(bad, PointLabel.NONTRAVERSABLE, PointLabel.TRAVERSABLE).astype(np.uint32)
    return labels, keep


class DriftMission:

    def __init__(self):
        from andabata_bullet_sim.world import load_world   # evaluation harness: the sim's world
        self.objects = load_world(rospy.get_param('~world')).objects
        self.out = rospy.get_param('~out')
        self.t_s = float(rospy.get_param('~t_s', 3.3))
        self.lock = threading.Lock()
        self.odom, self.truth, self.result = [], [], []
        rospy.Subscriber('odom', Odometry, self.on_odom, queue_size=50)
        rospy.Subscriber('ground_truth/odom', Odometry, self.on_truth, queue_size=50)
        self.contacts = set()
        rospy.Subscriber('ground_truth/collisions', Marker,
                         lambda m: self.contacts.add(m.text or m.ns))
        rospy.Subscriber('follow_waypoints/result', FollowWaypointsActionResult,
                         lambda m: self.result.append(m.result))
        self.pub = rospy.Publisher('points/classified', PointCloud2, queue_size=1)
        g = np.arange(-12.0, 12.0 + 1e-9, 0.25)
        gx, gy = np.meshgrid(g, g)
        inside = np.hypot(gx, gy) <= 12.0
        self.grid = np.column_stack([gx[inside], gy[inside]])

    def on_odom(self, m):
        with self.lock:
            self.odom.append((m.header.stamp.to_sec(), m.pose.pose.position.x,
                              m.pose.pose.position.y))

    def on_truth(self, m):
        with self.lock:
            self.truth.append((m.header.stamp.to_sec(), m.pose.pose.position.x,
                               m.pose.pose.position.y))

    def cloud(self):
        with self.lock:
            if not self.odom or not self.truth:
                return None
            o, t = self.odom[-1], self.truth[-1]
        world = self.grid + np.array(t[1:])
        labels, keep = oracle_labels(self.objects, world[:, 0], world[:, 1])
        pts = np.column_stack([world[keep] - np.array(t[1:]) + np.array(o[1:]),
                               np.zeros(int(keep.sum()))])
        return classified_cloud(pts, labels[keep], Header(stamp=rospy.Time.now(), frame_id='odom'))

    def run(self):
        while not rospy.is_shutdown() and not self.result:
            msg = self.cloud()
            if msg is not None:
                self.pub.publish(msg)
            try:
                rospy.sleep(self.t_s if msg is not None else 0.1)
            except rospy.ROSInterruptException:
                return
        with self.lock:
            o, t = np.array(self.odom), np.array(self.truth)
        report = drift(o[:, 0], o[:, 1:], t[:, 0], t[:, 1:])
        report['navigation.odometry_mission_reason'] = self.result[0].reason
        report['navigation.odometry_mission_sim_s'] = float(o[-1, 0] - o[0, 0])
        report['navigation.odometry_mission_contacts'] = len(self.contacts)  # things touched
        with open(self.out, 'w') as f:
            json.dump(report, f, indent=2, sort_keys=True)
        rospy.loginfo('drift: %s' % json.dumps(report, sort_keys=True))


def main():
    rospy.init_node('drift_mission')
    DriftMission().run()


if __name__ == '__main__':
    main()
