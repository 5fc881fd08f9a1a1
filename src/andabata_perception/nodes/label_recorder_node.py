#!/usr/bin/env python3
"""Evaluation only: the classifier's labels against the true label of every point, at runtime.

Needs the simulator's labels (publish_labels): points/features then carries each point's true
`label`, and points/classified the classifier's label for the same points in the same order.
Counts ground labelled nontraversable and obstacles labelled traversable per band of horizontal
distance from the robot (TF of ~robot_frame at the cloud's stamp, in the cloud's frame:
andabata_perception.label_rates), skips the first ~skip clouds (the robot settling), rewrites
~output (JSON) after every cloud and shuts down after ~clouds (the node is `required` in the
launch files that use it, which ends the run)."""
import os

import numpy as np
import rospy
import tf2_ros
from sensor_msgs.msg import PointCloud2

from andabata_msgs.cloud_arrays import CloudLayoutError, cloud_to_array
from andabata_perception.label_rates import LabelTally, match_classified


class LabelRecorder(object):
    def __init__(self):
        self.output = rospy.get_param('~output')
        self.wanted = int(rospy.get_param('~clouds'))
        self.skip = int(rospy.get_param('~skip'))
        self.robot_frame = rospy.get_param('~robot_frame')
        self.tally = LabelTally()
        self.tf = tf2_ros.Buffer(rospy.Duration(60.0))
        self.listener = tf2_ros.TransformListener(self.tf)
        self.features = {}
        self.seen = 0
        rospy.Subscriber('points/features', PointCloud2, self.on_features, queue_size=4,
                         buff_size=1 << 24)
        rospy.Subscriber('points/classified', PointCloud2, self.on_classified, queue_size=4,
                         buff_size=1 << 24)

    def on_features(self, cloud):
        self.features[cloud.header.stamp] = cloud
        while len(self.features) > 8:
            self.features.pop(min(self.features))

    def on_classified(self, cloud):
        feat = self.features.pop(cloud.header.stamp, None)
        if feat is None:
            rospy.logwarn_throttle(10.0, 'label_recorder: no points/features cloud of stamp %.3f'
                                   % cloud.header.stamp.to_sec())
            return
        self.seen += 1
        if self.seen <= self.skip or self.tally.clouds >= self.wanted:
            return
        try:
            truth = cloud_to_array(feat, required=['x', 'y', 'z', 'label'])
            pred = cloud_to_array(cloud, required=['x', 'y', 'z', 'label'])
            fxyz = np.stack([truth['x'], truth['y'], truth['z']], 1)
            match_classified(fxyz, np.stack([pred['x'], pred['y'], pred['z']], 1))
            t = self.tf.lookup_transform(cloud.header.frame_id, self.robot_frame,
                                         cloud.header.stamp, rospy.Duration(2.0))
        except (CloudLayoutError, ValueError, tf2_ros.TransformException) as e:
            rospy.logerr_throttle(5.0, 'label_recorder: cloud skipped: %s '
                                  '(publish_labels must be true)' % e)
            return
        centre = (t.transform.translation.x, t.transform.translation.y)
        self.tally.add(fxyz[:, :2], truth['label'], pred['label'][:len(truth)], centre)
        tmp = self.output + '.tmp'
        self.tally.save(tmp)
        os.replace(tmp, self.output)
        rospy.loginfo('label_recorder: cloud %d/%d, false red (worst band within 8 m) %s, missed '
                      '0-4 m %s', self.tally.clouds, self.wanted, self.tally.false_red(),
                      self.tally.missed())
        if self.tally.clouds >= self.wanted:
            rospy.signal_shutdown('recorded %d clouds' % self.wanted)


def main():
    rospy.init_node('label_recorder')
    try:
        LabelRecorder()
    except KeyError as e:
        rospy.logfatal('label_recorder: missing parameter %s' % e)
        raise SystemExit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
