"""run_mission's subscriber to the run's topics: messages -> plain values for MissionRecorder.

Imported once run_mission's rospy node is up (the ROS side of recorder.py, which has no ROS).
"""
import numpy as np
import rospy
from actionlib_msgs.msg import GoalStatusArray
from andabata_msgs.msg import (FollowWaypointsActionFeedback, FollowWaypointsActionGoal,
                               FollowWaypointsActionResult, MotionDirection,
                               PolarTraversabilityMap)
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import NavSatFix, PointCloud2
from visualization_msgs.msg import Marker

from andabata_bringup.mission_log import PolarMap
from andabata_bringup.recorder import MissionRecorder, cloud_header, cloud_points

CLOUD_BUFFER = 2 ** 24  # [bytes] a classified cloud of ~40k points in one read

class TopicRecorder(MissionRecorder):
    """MissionRecorder fed from the run's topics (messages -> plain values, under its lock)."""

    def __init__(self, log, monitor, world, config):
        super().__init__(log, monitor, world, config['log']['truth_rate'],
                         config['log']['cloud_stride'])
        action = config['action']
        lock = self._locked
        # (topic, type, callback, queue size). Contacts: the simulator publishes one
        # visualization_msgs/Marker per contact, ns = object class, text = object name.
        topics = [
            ('/clock', Clock, lock(lambda m: self.on_clock(m.clock.to_sec())), 10),
            ('ground_truth/odom', Odometry, lock(self._on_truth), 100),
            ('ground_truth/collisions', Marker, lock(lambda m: self.on_collision(
                m.header.stamp.to_sec(), ('%s %s' % (m.ns, m.text)).strip() or 'an obstacle')),
             50),
            ('gps/fix', NavSatFix, lock(lambda m: self.on_gps(
                m.header.stamp.to_sec(), m.status.status, m.latitude, m.longitude)), 10),
            ('points/levelled', rospy.AnyMsg,
             lock(lambda m: self.on_levelled(*cloud_header(m._buff))), 5),
            ('points/features', rospy.AnyMsg, lock(lambda m: self.arrival(
                'points/features', cloud_header(m._buff)[0])), 5),
            ('points/classified', PointCloud2, self._on_classified, 5),
            ('traversability_map', PolarTraversabilityMap, self._on_map, 20),
            ('motion_direction', MotionDirection, lock(lambda m: self.on_direction(
                m.scan_id, m.map_index, m.heading, m.goal_direction, m.direction, m.valid)), 20),
            (action + '/goal', FollowWaypointsActionGoal, lock(
                lambda m: self.goal_started(m.goal_id.stamp.to_sec()
                                            or m.header.stamp.to_sec())), 5),
            (action + '/feedback', FollowWaypointsActionFeedback, lock(
                lambda m: self.on_feedback(m.status.goal_id.stamp.to_sec(),
                                           m.feedback.current_index)), 20),
            (action + '/result', FollowWaypointsActionResult, lock(
                lambda m: self.on_result(m.result.success, m.result.reason or m.status.text,
                                         m.result.waypoints_reached)), 5),
            (action + '/status', GoalStatusArray, lock(lambda m: self.on_status(
                [(s.status, s.goal_id.stamp.to_sec(), s.text) for s in m.status_list])), 5),
        ]
        self.callbacks = {topic: callback for topic, _, callback, _ in topics}
        self.subs = [rospy.Subscriber(topic, msg_type, callback, queue_size=queue_size,
                                      buff_size=CLOUD_BUFFER if msg_type is PointCloud2
                                      else rospy.topics.DEFAULT_BUFF_SIZE)
                     for topic, msg_type, callback, queue_size in topics]

    def _locked(self, callback):
        def locked(msg):
            with self.lock:
                callback(msg)
        return locked

    def _on_truth(self, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        self.on_truth(msg.header.stamp.to_sec(), (p.x, p.y, p.z), (q.x, q.y, q.z, q.w))

    def _on_classified(self, msg):
        cloud = cloud_points(msg)  # outside the lock: the numpy copy of ~40k points
        with self.lock:
            self.on_classified(msg.header.stamp.to_sec(), msg.width * msg.height, cloud)

    def _on_map(self, msg):
        annuli = len(msg.radii) - 1
        labels = np.frombuffer(bytes(msg.labels), np.uint8).reshape(msg.num_sectors, annuli)
        m = PolarMap(scan_id=msg.scan_id, map_index=msg.map_index, stamp=msg.header.stamp.to_sec(),
                     center=(msg.center.x, msg.center.y), radii=np.array(msg.radii),
                     labels=labels, scan_stamp=msg.scan_stamp.to_sec())
        with self.lock:
            self.on_map(m)

    def finish(self):
        """Unsubscribes and moves the buffers into the log."""
        for s in self.subs:
            s.unregister()
        with self.lock:
            super().finish()
