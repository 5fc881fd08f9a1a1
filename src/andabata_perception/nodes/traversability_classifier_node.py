#!/usr/bin/env python3
"""points/features -> points/classified: the random forest labels every valid point
traversable or nontraversable; indefinite points (fewer than five neighbours) stay indefinite.
The no-return points of the same stamp (points/no_return, from the scan assembler) follow them
with label NO_RETURN."""
import os
import sys
import threading
import time

import diagnostic_updater
import rospkg
import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from sensor_msgs.msg import PointCloud2

from andabata_msgs.cloud_arrays import CloudLayoutError, array_to_cloud, cloud_to_array
from andabata_msgs.node_diagnostics import NodeDiagnostics
from andabata_perception.point_classification import (NoReturnMerger, classify_points, no_return_points,
                                                      required_fields)
from andabata_perception.traversability_forest import ModelError, TraversabilityForest


def _package_path(relative):
    if os.path.isabs(relative):
        return relative
    return os.path.join(rospkg.RosPack().get_path('andabata_perception'), relative)


class TraversabilityClassifier(object):
    def __init__(self):
        model = _package_path(rospy.get_param('~model'))
        data = _package_path(rospy.get_param('~training_data'))
        # A forest refit for another scikit-learn (Debian 13: ~30 s) is kept for the next start.
        cache = rospy.get_param('~refit_cache', os.path.join(rospkg.get_ros_home(), 'andabata'))
        self.forest = TraversabilityForest.load(model, data, log=rospy.logwarn, cache_dir=cache)
        # Threads for the trees' predictions (both cores of the robot's computer).
        self.forest.forest.n_jobs = int(rospy.get_param('~n_jobs'))
        rospy.loginfo('traversability_classifier: %s, features %s, %d trees',
                      model, self.forest.feature_names, len(self.forest.forest.estimators_))
        if not rospy.has_param('~no_return_wait'):
            raise ValueError('parameter %s not set (load config/perception.yaml)'
                             % rospy.resolve_name('~no_return_wait'))
        # s of wall time a classified cloud waits for its no-return points (they normally come first)
        self.merger = NoReturnMerger(float(rospy.get_param('~no_return_wait')))
        self.lock = threading.Lock()
        self.frame_of_no_return = None
        self.frame_of_features = None   # of the last points/features: no-return points must match
        self.model = model
        self.errors, self.last_error = 0, ''
        # before any callback can tick a rate
        d = rospy.get_param('~diagnostics')
        self.diag = NodeDiagnostics()  # publishes every ~diagnostic_period (1 s)
        self.out_rate = diagnostic_updater.HeaderlessTopicDiagnostic(
            'points/classified', self.diag, diagnostic_updater.FrequencyStatusParam(
                {'min': float(d['rate'][0]), 'max': float(d['rate'][1])}, 0.1, int(d['window'])))
        self.pub = rospy.Publisher('points/classified', PointCloud2, queue_size=2)
        self.no_return_sub = rospy.Subscriber('points/no_return', PointCloud2, self.on_no_return, queue_size=4,
                                              buff_size=1 << 22)
        self.sub = rospy.Subscriber('points/features', PointCloud2, self.callback, queue_size=2,
                                    buff_size=1 << 24)
        # Waiting clouds are released on wall time: a synchronous simulator holds its clock until
        # points/classified arrives, so a sim-time timer would stand still.
        self.expiry = threading.Thread(target=self.expire_on_wall_time, daemon=True)
        self.expiry.start()
        self.diag.add('model', self.diagnose)

    def diagnose(self, stat):
        """The model is loaded (or the node would not run); WARN for a period with dropped clouds."""
        with self.lock:
            errors, self.errors = self.errors, 0
        stat.summary(DiagnosticStatus.WARN if errors else DiagnosticStatus.OK,
                     'last error: %s' % self.last_error if errors else 'model loaded')
        stat.add('model', self.model)
        stat.add('features', ' '.join(self.forest.feature_names))
        stat.add('trees', len(self.forest.forest.estimators_))
        stat.add('dropped clouds', errors)

    def error(self, text):
        rospy.logerr_throttle(5.0, 'traversability_classifier: %s' % text)
        with self.lock:
            self.errors, self.last_error = self.errors + 1, text

    def publish(self, released):
        for _, header, points in released:
            self.pub.publish(array_to_cloud(points, header))
            self.out_rate.tick()

    def on_no_return(self, cloud):
        try:
            points = no_return_points(cloud_to_array(cloud, required=['x', 'y', 'z']))
        except CloudLayoutError as e:
            self.error('cloud on points/no_return dropped: %s' % e)
            return
        with self.lock:
            features = self.frame_of_features
        if features not in (None, cloud.header.frame_id):
            self.error('cloud on points/no_return dropped: frame %r, points/features in %r'
                       % (cloud.header.frame_id, features))
            return
        with self.lock:
            self.frame_of_no_return = cloud.header.frame_id
            self.publish(self.merger.add_no_return(cloud.header.stamp.to_nsec(), points))

    def callback(self, cloud):
        try:
            points = cloud_to_array(cloud, required=required_fields(self.forest))
            out, nonfinite = classify_points(points, self.forest)
        except CloudLayoutError as e:
            self.error('cloud on points/features dropped: %s' % e)
            return
        if nonfinite:
            self.error('%d of %d points on points/features have a NaN or infinite feature: '
                       'labelled indefinite' % (nonfinite, len(points)))
        with self.lock:
            self.frame_of_features = cloud.header.frame_id
            if self.no_return_sub.get_num_connections() == 0:
                self.publish(self.merger.expire(float('inf')))  # no assembler: nothing to wait for
                self.publish([(None, cloud.header, out)])
                return
            if self.frame_of_no_return not in (None, cloud.header.frame_id):
                rospy.logerr_throttle(5.0, 'traversability_classifier: points/no_return in frame %r, points/features '
                                      'in %r: no-return points not merged' % (self.frame_of_no_return,
                                                                              cloud.header.frame_id))
                self.publish(self.merger.expire(float('inf')))
                self.publish([(None, cloud.header, out)])
                return
            self.publish(self.merger.add_classified(cloud.header.stamp.to_nsec(), cloud.header, out,
                                                    time.monotonic()))

    def expire_on_wall_time(self):
        while not rospy.is_shutdown():
            time.sleep(0.05)
            with self.lock:
                self.publish(self.merger.expire(time.monotonic()))


def main():
    rospy.init_node('traversability_classifier')
    try:
        TraversabilityClassifier()
    except (ModelError, ValueError) as e:
        rospy.logfatal('traversability_classifier: %s' % e)
        sys.exit(1)
    except KeyError as e:
        rospy.logfatal('traversability_classifier: parameter %s not set (load '
                       'config/perception.yaml)' % e)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
