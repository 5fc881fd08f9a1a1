#!/usr/bin/env python3
"""view_node: headless views as sensor_msgs/Image (rgb8), drawn by andabata_navigation.views.

views/polar_map: every traversability_map with the motion_direction chosen on it (chosen
direction, goal, heading). views/classified_top: every points/classified from above, centred at
the robot (odom), with its footprint and a scale bar. A view's inputs are subscribed only while
its image has subscribers: with none, nothing is received, converted or drawn.
"""
import sys
import threading

import rospy
from cv_bridge import CvBridge
from diagnostic_msgs.msg import DiagnosticStatus
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image, PointCloud2

from andabata_msgs.msg import MotionDirection, PolarTraversabilityMap
from andabata_msgs.cloud_arrays import CloudLayoutError, classified_points
from andabata_msgs.node_diagnostics import NodeDiagnostics
from andabata_navigation.footprint import FootprintError, footprint_param
from andabata_navigation.odometry import euler_from_quaternion
from andabata_navigation.views import PolarMapView, ScanTopView


class LazyInputs(rospy.SubscribeListener):
    """Subscribes a view's inputs on its image's first subscriber, drops them after the last."""

    def __init__(self, inputs):
        super().__init__()
        self.lock, self.inputs, self.subs = threading.Lock(), inputs, []

    def peer_subscribe(self, _topic, _publish, _publish_single):
        with self.lock:
            if not self.subs:
                self.subs = [rospy.Subscriber(*args, **kwargs) for args, kwargs in self.inputs]

    def peer_unsubscribe(self, _topic, num_peers):
        with self.lock:
            if num_peers == 0:
                for sub in self.subs:
                    sub.unregister()
                self.subs = []


class ViewNode:

    def __init__(self):
        self.size = int(rospy.get_param('~image_size'))
        try:
            footprint = footprint_param(rospy.get_param('~footprint'),
                                        lambda: rospy.get_param('robot_description'))
        except FootprintError as err:
            raise ValueError('~footprint: %s' % err)
        self.top = ScanTopView(self.size, float(rospy.get_param('~range')), footprint,
                               int(rospy.get_param('~point_size')))
        self.polar = None   # PolarMapView, made for the geometry of the first map
        self.bridge = CvBridge()
        self.lock = threading.Lock()
        self.map = None     # the newest traversability_map, waiting for its motion_direction
        self.odom = None
        self.drawn = {'polar_map': 0, 'classified_top': 0}
        self.errors, self.last_error = 0, ''
        self.pub_polar = rospy.Publisher('views/polar_map', Image, queue_size=2,
                                         subscriber_listener=LazyInputs([
                                             (('traversability_map', PolarTraversabilityMap,
                                               self.on_map), {'queue_size': 3}),
                                             (('motion_direction', MotionDirection,
                                               self.on_direction), {'queue_size': 3})]))
        self.pub_top = rospy.Publisher('views/classified_top', Image, queue_size=2,
                                       subscriber_listener=LazyInputs([
                                           (('points/classified', PointCloud2, self.on_cloud),
                                            {'queue_size': 1, 'buff_size': 2 ** 24}),
                                           (('odom', Odometry, self.on_odom),
                                            {'queue_size': 1})]))
        self.diag = NodeDiagnostics()  # publishes every ~diagnostic_period (1 s)
        self.diag.add('views', self.diagnose)

    def error(self, text):
        rospy.logerr_throttle(5.0, 'view_node: %s' % text)
        with self.lock:
            self.errors, self.last_error = self.errors + 1, text

    def diagnose(self, stat):
        with self.lock:
            stat.summary(DiagnosticStatus.WARN if self.errors else DiagnosticStatus.OK,
                         'last error: %s' % self.last_error if self.errors else 'ok')
            for name, n in self.drawn.items():
                stat.add('%s images' % name, n)
            stat.add('polar_map subscribers', self.pub_polar.get_num_connections())
            stat.add('classified_top subscribers', self.pub_top.get_num_connections())
            stat.add('errors', self.errors)
            self.errors = 0   # WARN for the period in which an error came

    def on_map(self, msg):
        with self.lock:
            self.map = msg

    def on_direction(self, d):
        with self.lock:
            m = self.map
        if m is None or (m.scan_id, m.map_index, m.header.stamp) != (
                d.scan_id, d.map_index, d.header.stamp):
            return   # its map was not received (yet): nothing to draw it on
        if self.pub_polar.get_num_connections() == 0:
            return
        try:
            if self.polar is None or not self.polar.fits(self.size, m.radii, m.num_sectors):
                self.polar = PolarMapView(self.size, m.radii, m.num_sectors)
            img = self.polar.draw(bytearray(m.labels), d.direction if d.valid else float('nan'),
                                  d.goal_direction, d.heading,
                                  'scan %d map %d%s' % (m.scan_id, m.map_index + 1,
                                                        '' if d.valid else ' (stop)'))
        except ValueError as err:
            self.error('traversability_map not drawn: %s' % err)
            return
        self.publish(self.pub_polar, img, m.header, 'polar_map')

    def on_odom(self, msg):
        with self.lock:
            self.odom = msg

    def on_cloud(self, msg):
        if self.pub_top.get_num_connections() == 0:
            return
        with self.lock:
            odom = self.odom
        if odom is None:
            rospy.logwarn_throttle(5.0, 'view_node: classified_top waits for odom')
            return
        if odom.header.frame_id.lstrip('/') != msg.header.frame_id.lstrip('/'):
            self.error('points/classified in frame %r, odom in %r: not drawn'
                       % (msg.header.frame_id, odom.header.frame_id))
            return
        try:
            points, labels = classified_points(msg)
        except CloudLayoutError as err:
            self.error('points/classified not drawn: %s' % err)
            return
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        heading = euler_from_quaternion(q.x, q.y, q.z, q.w)[2]
        img = self.top.draw(points, labels, p.x, p.y, heading, '%d points' % len(labels))
        self.publish(self.pub_top, img, msg.header, 'classified_top')

    def publish(self, pub, img, header, name):
        out = self.bridge.cv2_to_imgmsg(img, encoding='rgb8')
        out.header = header
        pub.publish(out)
        with self.lock:
            self.drawn[name] += 1


def main():
    rospy.init_node('view_node')
    try:
        ViewNode()
    except (KeyError, ValueError) as err:
        rospy.logfatal('view_node: bad or missing parameter %s (navigation.launch loads '
                       'config/navigation.yaml)' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
