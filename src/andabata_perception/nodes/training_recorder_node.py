#!/usr/bin/env python3
"""Training only: records the clouds the C++ nodes publish in a simulated world to one npz.

points/features (all candidate features, ground-truth label) with the scan centre (TF
odom -> laser_link at the cloud's stamp), and points/levelled (for the test fixture). After
~clouds feature clouds (the first ~skip are ignored: the robot is still settling) it writes
~output and shuts the launch down (the node is `required`); shut down earlier (the run ended
by another node or by the user) it writes the clouds it has."""
import os
import threading

import numpy as np
import rospy
import tf2_ros
from sensor_msgs.msg import PointCloud2

from andabata_msgs.cloud_arrays import CloudLayoutError, cloud_to_array


class TrainingRecorder(object):
    def __init__(self):
        self.output = rospy.get_param('~output')
        self.wanted = int(rospy.get_param('~clouds', 8))
        self.skip = int(rospy.get_param('~skip', 1))
        self.feature_names = list(rospy.get_param('feature_extractor/features'))
        self.sensor_frame = rospy.get_param('~sensor_frame', 'laser_link')
        self.tf = tf2_ros.Buffer(rospy.Duration(60.0))
        self.listener = tf2_ros.TransformListener(self.tf)
        self.levelled = {}
        self.parts = []
        self.seen = 0
        self.lock = threading.Lock()
        self.written = False
        rospy.on_shutdown(self.write)
        rospy.Subscriber('points/levelled', PointCloud2, self.on_levelled, queue_size=4, buff_size=1 << 24)
        rospy.Subscriber('points/features', PointCloud2, self.on_features, queue_size=4, buff_size=1 << 24)

    def on_levelled(self, cloud):
        self.levelled[cloud.header.stamp] = cloud

    def on_features(self, cloud):
        self.seen += 1
        if self.seen <= self.skip or len(self.parts) >= self.wanted:
            return
        try:
            pts = cloud_to_array(cloud, required=['x', 'y', 'z', 'valid', 'label'] + self.feature_names)
            t = self.tf.lookup_transform(cloud.header.frame_id, self.sensor_frame, cloud.header.stamp,
                                         rospy.Duration(2.0))
        except (CloudLayoutError, tf2_ros.TransformException) as e:
            rospy.logerr('training_recorder: cloud skipped: %s', e)
            return
        centre = np.array([t.transform.translation.x, t.transform.translation.y, t.transform.translation.z])
        lev = self.levelled.pop(cloud.header.stamp, None)
        lev_pts = cloud_to_array(lev, required=['x', 'y', 'z', 'label']) if lev is not None else None
        with self.lock:
            if self.written:
                return
            self.parts.append((cloud.header.stamp.to_sec(), centre, pts, lev_pts))
        self.levelled = {s: c for s, c in self.levelled.items() if s > cloud.header.stamp}
        rospy.loginfo('training_recorder: cloud %d/%d, %d points', len(self.parts), self.wanted, pts.shape[0])
        if len(self.parts) >= self.wanted:
            self.write()
            rospy.signal_shutdown('recorded %d clouds' % self.wanted)

    def write(self):
        with self.lock:
            if not self.written:
                self.written = True
                self.write_parts()

    def write_parts(self):
        if not self.parts:
            rospy.logwarn('training_recorder: nothing recorded, %s not written', self.output)
            return
        pts = [p[2] for p in self.parts]
        out = {
            'feature_names': np.array(self.feature_names),
            'xyz': np.concatenate([np.stack([p['x'], p['y'], p['z']], 1) for p in pts]).astype(np.float32),
            'features': np.concatenate([np.stack([p[n] for n in self.feature_names], 1) for p in pts]
                                       ).astype(np.float32),
            'valid': np.concatenate([p['valid'] for p in pts]).astype(np.uint8),
            'label': np.concatenate([p['label'] for p in pts]).astype(np.uint8),
            'cloud': np.concatenate([np.full(p.shape[0], i, np.uint16) for i, p in enumerate(pts)]),
            'centres': np.array([p[1] for p in self.parts], dtype=np.float32),
            'stamps': np.array([p[0] for p in self.parts]),
        }
        # Levelled clouds (x, y, z, label) for the fixture; empty where not received.
        for i, part in enumerate(self.parts):
            lev = part[3]
            if lev is not None:
                out['levelled_%d' % i] = np.stack([lev['x'], lev['y'], lev['z']], 1).astype(np.float32)
                out['levelled_label_%d' % i] = lev['label'].astype(np.uint8)
        os.makedirs(os.path.dirname(os.path.abspath(self.output)), exist_ok=True)
        tmp = self.output + '.tmp.npz'  # a complete file or none, also when killed while writing
        np.savez_compressed(tmp, **out)
        os.replace(tmp, self.output)
        rospy.loginfo('training_recorder: wrote %s (%d points)', self.output, out['xyz'].shape[0])


def main():
    rospy.init_node('training_recorder')
    TrainingRecorder()
    rospy.spin()


if __name__ == '__main__':
    main()
