#!/usr/bin/env python3
"""points/features -> points/classified: the random forest labels every valid point
traversable or nontraversable; indefinite points (fewer than five neighbours) stay indefinite."""
import os
import sys

import rospkg
import rospy
from sensor_msgs.msg import PointCloud2

from andabata_perception.cloud_arrays import CloudLayoutError, array_to_cloud, cloud_to_array
from andabata_perception.point_classification import classify_points, required_fields
from andabata_perception.traversability_forest import ModelError, TraversabilityForest


def _package_path(relative):
    if os.path.isabs(relative):
        return relative
    return os.path.join(rospkg.RosPack().get_path('andabata_perception'), relative)


class TraversabilityClassifier(object):
    def __init__(self):
        model = _package_path(rospy.get_param('~model', 'models/traversability_forest.pkl.gz'))
        data = _package_path(rospy.get_param('~training_data', 'data/training_data.npz'))
        # A forest refit for another scikit-learn (Debian 13: ~30 s) is kept for the next start.
        cache = rospy.get_param('~refit_cache', os.path.join(rospkg.get_ros_home(), 'andabata'))
        self.forest = TraversabilityForest.load(model, data, log=rospy.logwarn, cache_dir=cache)
        # Threads for the trees' predictions (both cores of the robot's computer).
        self.forest.forest.n_jobs = int(rospy.get_param('~n_jobs', 1))
        rospy.loginfo('traversability_classifier: %s, features %s, %d trees',
                      model, self.forest.feature_names, len(self.forest.forest.estimators_))
        self.pub = rospy.Publisher('points/classified', PointCloud2, queue_size=2)
        self.sub = rospy.Subscriber('points/features', PointCloud2, self.callback, queue_size=2,
                                    buff_size=1 << 24)

    def callback(self, cloud):
        try:
            points = cloud_to_array(cloud, required=required_fields(self.forest))
            out = classify_points(points, self.forest)
        except CloudLayoutError as e:
            rospy.logerr_throttle(5.0, 'traversability_classifier: cloud on points/features dropped: %s' % e)
            return
        self.pub.publish(array_to_cloud(out, cloud.header))


def main():
    rospy.init_node('traversability_classifier')
    try:
        TraversabilityClassifier()
    except ModelError as e:
        rospy.logfatal('traversability_classifier: %s' % e)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
