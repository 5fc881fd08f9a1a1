#!/usr/bin/env python3
"""Odometry drift on a short simulated mission (evaluation only: reads ground_truth/odom).

Run by bench/odometry_drift.launch (simulator + navigation.launch + send_mission + this node):

  roslaunch andabata_navigation/bench/odometry_drift.launch out:=$PWD/results/drift.json

Stands in for perception with empty classified clouds, one every t_s of sim time (an empty polar
map blocks nothing, so the robot heads for its GPS waypoint), records `odom` and
`ground_truth/odom`, and when the mission's result arrives writes the drift JSON of
odometry_drift.drift() and exits (the launch ends with it).
"""
import json
import os
import sys

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2

from andabata_msgs.msg import FollowWaypointsActionResult

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from odometry_drift import drift  # noqa: E402

from andabata_navigation.cloud import make_classified_fields  # noqa: E402


def main():
    rospy.init_node('drift_mission')
    out = rospy.get_param('~out')
    t_s = float(rospy.get_param('~t_s', 3.3))
    odom, truth, result = [], [], []
    rospy.Subscriber('odom', Odometry, lambda m: odom.append(
        (m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y)))
    rospy.Subscriber('ground_truth/odom', Odometry, lambda m: truth.append(
        (m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y)))
    rospy.Subscriber('follow_waypoints/result', FollowWaypointsActionResult,
                     lambda m: result.append(m.result))
    pub = rospy.Publisher('points/classified', PointCloud2, queue_size=1)
    seq = 0
    while not rospy.is_shutdown() and not result:
        msg = PointCloud2(height=1, width=0, fields=make_classified_fields(), point_step=16,
                          row_step=0, data=b'', is_dense=True)
        msg.header.stamp, msg.header.frame_id, msg.header.seq = rospy.Time.now(), 'odom', seq
        pub.publish(msg)
        seq += 1
        try:
            rospy.sleep(t_s)
        except rospy.ROSInterruptException:
            return
    o, t = np.array(odom), np.array(truth)
    report = drift(o[:, 0], o[:, 1:], t[:, 0], t[:, 1:])
    report['navigation.odometry_mission_reason'] = result[0].reason
    report['navigation.odometry_mission_sim_s'] = float(o[-1, 0] - o[0, 0])
    with open(out, 'w') as f:
        json.dump(report, f, indent=2, sort_keys=True)
    rospy.loginfo('drift: %s' % json.dumps(report, sort_keys=True))


if __name__ == '__main__':
    main()
