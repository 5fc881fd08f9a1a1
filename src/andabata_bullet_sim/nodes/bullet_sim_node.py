#!/usr/bin/env python3
"""ROS wrapper of the Andabata simulator: parameters in, sensor messages and /clock out."""
import math
import os
import signal
import threading
import time
import warnings

import rospkg
import rospy
import yaml
from andabata_msgs.msg import ScanLabels
from andabata_msgs.srv import SetPose, SetPoseResponse
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, LaserScan, NavSatFix, NavSatStatus
from std_srvs.srv import SetBool, SetBoolResponse
from visualization_msgs.msg import Marker

from andabata_bullet_sim import config
from andabata_bullet_sim.simulator import Simulator
from andabata_bullet_sim.world import WorldError, load_world

CLASS_NAMES = {2: 'rock', 3: 'trunk', 4: 'canopy', 5: 'grass', 6: 'fence', 7: 'barrier',
               10: 'box', 11: 'cylinder'}


def _stamp(t):
    return rospy.Time.from_sec(t)


class BulletSimNode:
    def __init__(self):
        rp = rospkg.RosPack()
        sim_dir = rp.get_path('andabata_bullet_sim')
        bringup = rp.get_path('andabata_bringup')
        world_path = rospy.get_param('~world', '') or os.path.join(sim_dir, 'worlds', 'default.yaml')
        urdf = rospy.get_param('~urdf', '') or os.path.join(bringup, 'urdf', 'andabata.urdf')
        robot_cfg = rospy.get_param('~robot_config', '') or os.path.join(bringup, 'config', 'robot.yaml')
        sim_cfg = rospy.get_param('~sim_config', '') or os.path.join(sim_dir, 'config', 'sim.yaml')
        mission = rospy.get_param('~mission', '')
        self.rtf = float(rospy.get_param('~real_time_factor', 1.0))
        self.labels = bool(rospy.get_param('~publish_labels', False))
        self.synchronous = bool(rospy.get_param('~synchronous', False))
        self.sync_timeout = float(rospy.get_param('~sync_timeout', 10.0))
        sync_topic = rospy.get_param('~sync_topic', 'traversability_map')
        seed = int(rospy.get_param('~seed', 0))
        noise = bool(rospy.get_param('~noise', True))
        if not (self.rtf >= 0 and math.isfinite(self.rtf)):
            raise ValueError('~real_time_factor must be >= 0, got %r' % self.rtf)
        world = load_world(world_path)
        start = None
        if mission:
            start = self._mission_start(mission)
        self.sim = Simulator(world, urdf, config.load_robot_config(robot_cfg),
                             config.load_sim_config(sim_cfg), seed=seed, labels=self.labels,
                             noise=noise, start=start)
        d = world.datum
        rospy.set_param('~datum', {'latitude': d['latitude'], 'longitude': d['longitude'],
                                   'altitude': d['altitude']})
        lc = self.sim.cfg['laser']
        self.scan_template = dict(angle_min=lc['angle_min'], angle_max=lc['angle_max'],
                                  angle_increment=(lc['angle_max'] - lc['angle_min']) / (lc['beams'] - 1),
                                  time_increment=lc['time_increment'], scan_time=1.0 / lc['rate'],
                                  range_min=lc['range_min'], range_max=lc['range_max'])
        self.lock = threading.Lock()
        self.paused = False
        self.sync_count = 0
        self.last_warn = 0.0
        # ~publish_queue < 0 (default): rospy's queue per connection, as sized below. 0: none,
        # publish() writes to the sockets itself: ~50 us less CPU per message and connection
        # (a quarter of the budget at 10x real time), but a subscriber that stops reading then
        # slows the simulator down instead of losing messages.
        pq = int(rospy.get_param('~publish_queue', -1))

        def qs(default):
            return default if pq < 0 else (pq or None)
        with warnings.catch_warnings():  # rospy warns of queue_size None, wanted with 0
            warnings.simplefilter('ignore', SyntaxWarning)
            self.pub_clock = rospy.Publisher('/clock', Clock, queue_size=qs(10))
            self.pub_scan = rospy.Publisher('scan', LaserScan, queue_size=qs(50))
            self.pub_js = rospy.Publisher('joint_states', JointState, queue_size=qs(50))
            self.pub_imu = rospy.Publisher('imu/data', Imu, queue_size=qs(50))
            self.pub_gps = rospy.Publisher('gps/fix', NavSatFix, queue_size=qs(10))
            self.pub_gt = rospy.Publisher('ground_truth/odom', Odometry, queue_size=qs(50))
            self.pub_col = rospy.Publisher('ground_truth/collisions', Marker, queue_size=qs(50))
            self.pub_labels = (rospy.Publisher('ground_truth/scan_labels', ScanLabels,
                                               queue_size=qs(50)) if self.labels else None)
        rospy.Subscriber('cmd_vel', Twist, self._on_cmd, queue_size=1)
        if self.synchronous:
            rospy.Subscriber(sync_topic, rospy.AnyMsg, self._on_sync, queue_size=10)
        rospy.Service('~set_pose', SetPose, self._on_set_pose)
        rospy.Service('~pause', SetBool, self._on_pause)
        rospy.loginfo('bullet_sim: world %s (%s), real_time_factor %g, synchronous %s, labels %s',
                      world_path, world.name, self.rtf, self.synchronous, self.labels)

    @staticmethod
    def _mission_start(path):
        try:
            with open(path) as f:
                m = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError) as e:
            raise ValueError('~mission %s: %s' % (path, e))
        s = m.get('start') if isinstance(m, dict) else None
        if s is None:
            return None
        try:
            return float(s['x']), float(s['y']), float(s.get('yaw', 0.0))
        except (KeyError, TypeError, ValueError):
            raise ValueError('%s: start: must be {x, y, yaw} in metres/radians' % path)

    # --- callbacks ------------------------------------------------------------------------
    def _on_cmd(self, msg):
        with self.lock:
            ok = self.sim.command(msg.linear.x, msg.angular.z)
        if not ok:
            now = time.monotonic()
            if now - self.last_warn > 5.0:
                self.last_warn = now
                rospy.logwarn('bullet_sim: ignoring non-finite cmd_vel (%r, %r); robot stops',
                              msg.linear.x, msg.angular.z)

    def _on_sync(self, _msg):
        self.sync_count += 1

    def _on_set_pose(self, req):
        with self.lock:
            ok, text = self.sim.reset_pose(req.x, req.y, req.yaw)
        return SetPoseResponse(success=ok, message=text)

    def _on_pause(self, req):
        self.paused = bool(req.data)
        return SetBoolResponse(success=True, message='paused' if self.paused else 'running')

    # --- publishing -----------------------------------------------------------------------
    def _publish(self, out):
        t = self.sim.time
        stamp = _stamp(t)
        if 'joint_states' in out:
            names, pos, vel, eff = out['joint_states']
            msg = JointState(name=names, position=pos, velocity=vel, effort=eff)
            msg.header.stamp = stamp
            self.pub_js.publish(msg)
        if 'imu' in out:
            d = out['imu']
            ic = self.sim.cfg['imu']
            msg = Imu()
            msg.header.stamp = stamp
            msg.header.frame_id = 'imu_link'
            o = msg.orientation
            o.x, o.y, o.z, o.w = d['orientation']
            msg.orientation_covariance = [ic['roll_pitch_noise_std'] ** 2, 0, 0, 0,
                                          ic['roll_pitch_noise_std'] ** 2, 0, 0, 0,
                                          ic['yaw_noise_std'] ** 2]
            a = msg.angular_velocity
            a.x, a.y, a.z = d['angular_velocity']
            msg.angular_velocity_covariance = [ic['gyro_noise_std'] ** 2, 0, 0, 0,
                                               ic['gyro_noise_std'] ** 2, 0, 0, 0,
                                               ic['gyro_noise_std'] ** 2]
            la = msg.linear_acceleration
            la.x, la.y, la.z = d['linear_acceleration']
            msg.linear_acceleration_covariance = [ic['accel_noise_std'] ** 2, 0, 0, 0,
                                                  ic['accel_noise_std'] ** 2, 0, 0, 0,
                                                  ic['accel_noise_std'] ** 2]
            self.pub_imu.publish(msg)
        if 'gps' in out:
            lat, lon, alt, var = out['gps']
            msg = NavSatFix(latitude=lat, longitude=lon, altitude=alt)
            msg.header.stamp = stamp
            msg.header.frame_id = 'gps_link'
            msg.status.status = NavSatStatus.STATUS_FIX
            msg.status.service = NavSatStatus.SERVICE_GPS
            alt_var = self.sim.cfg['gps']['altitude_noise_std'] ** 2 + var
            msg.position_covariance = [var, 0, 0, 0, var, 0, 0, 0, alt_var]
            msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
            self.pub_gps.publish(msg)
        if 'ground_truth' in out:
            g = out['ground_truth']
            msg = Odometry()
            msg.header.stamp = stamp
            msg.header.frame_id = 'world'
            msg.child_frame_id = 'base_link'
            p = msg.pose.pose.position
            p.x, p.y, p.z = g['position']
            q = msg.pose.pose.orientation
            q.x, q.y, q.z, q.w = g['orientation']
            tw = msg.twist.twist
            tw.linear.x, tw.linear.y, tw.linear.z = g['linear']
            tw.angular.x, tw.angular.y, tw.angular.z = g['angular']
            self.pub_gt.publish(msg)
        for name, cls, point, force in out.get('collisions', ()):
            m = Marker(ns=CLASS_NAMES.get(cls, 'unknown'), text=name, type=Marker.SPHERE,
                       action=Marker.ADD)
            m.header.stamp = stamp
            m.header.frame_id = 'world'
            m.id = cls
            m.pose.position.x, m.pose.position.y, m.pose.position.z = point
            m.pose.orientation.w = 1.0
            m.scale.x = m.scale.y = m.scale.z = 0.1 + 0.001 * force
            m.color.r, m.color.a = 1.0, 1.0
            m.lifetime = rospy.Duration(0.5)
            self.pub_col.publish(m)
        if 'scan' in out:
            s = out['scan']
            msg = LaserScan(ranges=s.ranges.tolist(), **self.scan_template)
            msg.header.stamp = _stamp(s.stamp)
            msg.header.frame_id = 'laser_link'
            self.pub_scan.publish(msg)
            if self.pub_labels is not None:
                lab = ScanLabels(labels=s.labels.tobytes(), object_classes=s.classes.tobytes())
                lab.header = msg.header
                self.pub_labels.publish(lab)

    def spin(self):
        wall0, sim0 = time.monotonic(), self.sim.time
        self.pub_clock.publish(Clock(clock=_stamp(self.sim.time)))
        while not rospy.is_shutdown():
            if self.paused:
                time.sleep(0.01)
                wall0, sim0 = time.monotonic(), self.sim.time
                continue
            with self.lock:
                out = self.sim.step()
            self.pub_clock.publish(Clock(clock=_stamp(self.sim.time)))
            self._publish(out)
            s = out.get('scan')
            if self.synchronous and s is not None and s.completes_half_turn:
                self._hold()
                wall0, sim0 = time.monotonic(), self.sim.time
            if self.rtf > 0:
                ahead = wall0 + (self.sim.time - sim0) / self.rtf - time.monotonic()
                if ahead > 0:
                    time.sleep(ahead)
                elif ahead < -1.0:  # cannot keep up: do not try to catch up later
                    wall0, sim0 = time.monotonic(), self.sim.time

    def _hold(self):
        """Synchronous mode: wait for the stack's answer to the scan just completed."""
        count = self.sync_count
        deadline = time.monotonic() + self.sync_timeout
        while self.sync_count == count and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.002)
        if self.sync_count == count and not rospy.is_shutdown():
            rospy.logwarn_throttle(30.0, 'bullet_sim: no message on the sync topic within %.1f s '
                                   'of a half turn; running on', self.sync_timeout)

    def close(self):
        self.sim.close()


def main():
    rospy.init_node('bullet_sim', disable_signals=True)
    stop = threading.Event()

    def on_signal(signum, _frame):
        stop.set()
        rospy.signal_shutdown('signal %d' % signum)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    try:
        node = BulletSimNode()
    except (WorldError, ValueError, OSError) as e:
        rospy.logfatal('bullet_sim: %s', e)
        raise SystemExit(1)
    try:
        node.spin()
    finally:
        node.close()


if __name__ == '__main__':
    main()
