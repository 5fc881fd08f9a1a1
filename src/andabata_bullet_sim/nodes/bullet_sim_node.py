#!/usr/bin/env python3
"""ROS wrapper of the Andabata simulator: parameters in, sensor messages and /clock out."""
import math
import signal
import threading
import time
import warnings

import diagnostic_updater
import rospy
import yaml
from andabata_msgs.msg import PolarTraversabilityMap, ScanLabels
from andabata_msgs.srv import SetPose, SetPoseResponse
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, LaserScan, MagneticField, NavSatFix
from std_srvs.srv import SetBool, SetBoolResponse
from visualization_msgs.msg import Marker

from andabata_bullet_sim import config, messages
from andabata_bullet_sim.clock_gate import ClockGate
from andabata_bullet_sim.sim_process import SimulatorProcess
from andabata_bullet_sim.tcp_nodelay import set_tcp_nodelay
from andabata_bullet_sim.world import WorldError, load_world


class _NoDelay(rospy.SubscribeListener):
    """Nagle's algorithm off on each new subscriber's socket (see tcp_nodelay.py)."""

    def __init__(self):
        self.publishers = {}  # resolved topic name -> rospy.Publisher

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        pub = self.publishers.get(topic_name)
        if pub is not None:  # the new connection is among its connections
            set_tcp_nodelay(pub)


class BulletSimNode:
    def __init__(self):
        world_path = rospy.get_param('~world', '') or config.DEFAULT_WORLD
        urdf = rospy.get_param('~urdf', '') or config.DEFAULT_URDF
        robot_cfg = rospy.get_param('~robot_config', '') or config.DEFAULT_ROBOT_CONFIG
        sim_cfg = rospy.get_param('~sim_config', '') or config.DEFAULT_SIM_CONFIG
        mission = rospy.get_param('~mission', '')
        self.rtf = float(rospy.get_param('~real_time_factor', 1.0))
        self.labels = bool(rospy.get_param('~publish_labels', False))
        self.synchronous = bool(rospy.get_param('~synchronous', False))
        seed = int(rospy.get_param('~seed', 0))
        noise = bool(rospy.get_param('~noise', True))
        if not (self.rtf >= 0 and math.isfinite(self.rtf)):
            raise ValueError('~real_time_factor must be >= 0, got %r' % self.rtf)
        world = load_world(world_path)
        start = None
        if mission:
            start = self._mission_start(mission)
        sim_cfg = config.load_sim_config(sim_cfg)
        # The core steps in a process of its own while this one publishes.
        self.sim = SimulatorProcess(world, urdf, config.load_robot_config(robot_cfg), sim_cfg,
                                    seed=seed, labels=self.labels, noise=noise, start=start,
                                    ahead=sim_cfg['process']['steps_ahead'])
        d = world.datum
        rospy.set_param('~datum', {'latitude': d['latitude'], 'longitude': d['longitude'],
                                   'altitude': d['altitude']})
        self.paused = False
        # /clock every few physics steps: each message wakes the timers of every node.
        self.clock_every = int(round(self.sim.rate / self.sim.cfg['clock']['rate']))
        self.clock_sent = None  # sim time [s] last published on /clock
        # Synchronous mode (clock_gate.py): the clock waits for the stack's maps and answers.
        sync = self.sim.cfg['sync']
        self.gate = ClockGate(float(sync['run_on']), float(sync['max_lag']),
                              float(rospy.get_param('~sync_timeout', sync['timeout'])),
                              self.sim.scan_period)
        # Topics the stack must publish before the clock starts (space-separated names).
        self.sync_wait_for = str(rospy.get_param('~sync_wait_for', '')).split()
        self.sync_startup_timeout = float(sync['startup_timeout'])
        self.last_warn = 0.0
        # ~publish_queue 0 (default): no queues, publish() writes to the subscribers' sockets
        # itself: no message is lost, and a subscriber that stops reading slows the simulator
        # down. < 0: rospy's queue per connection, sized below (N > 0: N for all): a slow
        # subscriber loses the oldest messages instead, but every message then costs a thread
        # hand-off per connection, ~50 us of CPU (half the simulator's time in a mission).
        pq = int(rospy.get_param('~publish_queue', 0))

        nodelay = _NoDelay()

        def publisher(topic, msg_type, queue_size):
            with warnings.catch_warnings():  # rospy warns of queue_size None, wanted with 0
                warnings.simplefilter('ignore', SyntaxWarning)
                pub = rospy.Publisher(topic, msg_type, subscriber_listener=nodelay,
                                      queue_size=queue_size if pq < 0 else (pq or None))
            nodelay.publishers[pub.resolved_name] = pub
            return pub
        self.pub_clock = publisher('/clock', Clock, 10)
        self.pub_scan = publisher('scan', LaserScan, 50)
        self.pub_js = publisher('joint_states', JointState, 50)
        self.pub_imu = publisher('imu/data', Imu, 50)
        self.pub_mag = publisher('imu/mag', MagneticField, 50)
        self.pub_gps = publisher('gps/fix', NavSatFix, 10)
        self.pub_gt = publisher('ground_truth/odom', Odometry, 50)
        self.pub_col = publisher('ground_truth/collisions', Marker, 50)
        self.pub_labels = (publisher('ground_truth/scan_labels', ScanLabels, 50)
                           if self.labels else None)
        rospy.Subscriber('cmd_vel', Twist, self._on_cmd, queue_size=1, tcp_nodelay=True)
        if self.synchronous:
            rospy.Subscriber('traversability_map', PolarTraversabilityMap, self._on_map,
                             queue_size=10, tcp_nodelay=True)
            rospy.Subscriber('odom', Odometry, self._on_odom, queue_size=1, tcp_nodelay=True)
        rospy.Service('~set_pose', SetPose, self._on_set_pose)
        rospy.Service('~pause', SetBool, self._on_pause)
        rospy.loginfo('bullet_sim: world %s (%s), real_time_factor %g, synchronous %s, labels %s',
                      world_path, world.name, self.rtf, self.synchronous, self.labels)
        self.diag = diagnostic_updater.Updater()
        self.diag.setHardwareID('andabata')
        self.diag.add('simulator', self.diagnose)
        self.diag_last = (time.monotonic(), self.sim.time, 0)   # wall, sim time, sync timeouts
        # On wall time: a held clock must not hold the simulator's own diagnostics.
        threading.Thread(target=self._diagnostics, daemon=True).start()

    def _diagnostics(self):
        while not rospy.is_shutdown():
            time.sleep(float(rospy.get_param('~diagnostic_period', 1.0)))
            self.diag.force_update()

    def diagnose(self, stat):
        """Real-time factor since the last update; WARN when the sync gate timed out since."""
        holds, lag = self.gate.map_holds, self.gate.lag_holds
        wall, sim, timeouts = time.monotonic(), self.sim.time, holds.timeouts + lag.timeouts
        wall0, sim0, timeouts0 = self.diag_last
        self.diag_last = (wall, sim, timeouts)
        stat.summary(DiagnosticStatus.WARN if timeouts > timeouts0 else DiagnosticStatus.OK,
                     'sync gate timed out (stack too slow)' if timeouts > timeouts0 else
                     'paused' if self.paused else 'running')
        stat.add('rtf', '%.2f' % ((sim - sim0) / max(wall - wall0, 1e-9)))
        stat.add('rtf wanted', '%g' % self.rtf if self.rtf > 0 else 'as fast as possible')
        stat.add('sim time [s]', '%.1f' % sim)
        if self.synchronous:
            stat.add('sync: holds', holds.holds + lag.holds)
            stat.add('sync: wall time held [s]', '%.1f' % (holds.held + lag.held))
            stat.add('sync: timeouts', timeouts)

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
        if self.synchronous:
            self.gate.answer('cmd_vel', self.sim.time, self.sim.time)
        ok = self.sim.command(msg.linear.x, msg.angular.z)
        if not ok:
            now = time.monotonic()
            if now - self.last_warn > 5.0:
                self.last_warn = now
                rospy.logwarn('bullet_sim: ignoring non-finite cmd_vel (%r, %r); robot stops',
                              msg.linear.x, msg.angular.z)

    def _on_map(self, msg):
        self.gate.on_map(msg.map_index, msg.scan_stamp.to_sec())

    def _on_odom(self, msg):
        self.gate.answer('odom', msg.header.stamp.to_sec(), self.sim.time)

    def _on_set_pose(self, req):
        ok, text = self.sim.reset_pose(req.x, req.y, req.yaw)
        return SetPoseResponse(success=ok, message=text)

    def _on_pause(self, req):
        self.paused = bool(req.data)
        return SetBoolResponse(success=True, message='paused' if self.paused else 'running')

    # --- publishing -----------------------------------------------------------------------
    def _publish(self, out):
        t, cfg = self.sim.time, self.sim.cfg
        if 'joint_states' in out:
            self.pub_js.publish(messages.to_joint_states(t, *out['joint_states']))
        if 'imu' in out:
            d = out['imu']
            imu = messages.to_imu(t, d['orientation'], d['angular_velocity'],
                                  d['linear_acceleration'], cfg['imu'])
            self.pub_imu.publish(imu)
            self.pub_mag.publish(messages.to_mag(imu.header, d['magnetic_field'],
                                                 cfg['magnetometer']['noise_std']))
        if 'gps' in out:
            self.pub_gps.publish(messages.to_navsat_fix(t, *out['gps'],
                                                        cfg['gps']['altitude_noise_std']))
        if 'ground_truth' in out:
            g = out['ground_truth']
            self.pub_gt.publish(messages.to_ground_truth_odom(
                t, g['position'], g['orientation'], g['linear'], g['angular']))
        for collision in out.get('collisions', ()):
            self.pub_col.publish(messages.to_collision_marker(t, *collision))
        if 'scan' in out:
            s = out['scan']
            scan = messages.to_laser_scan(s.stamp, s.ranges, cfg['laser'])
            self.pub_scan.publish(scan)
            if self.pub_labels is not None:
                self.pub_labels.publish(messages.to_scan_labels(scan.header, s.labels, s.classes))

    def _publish_clock(self):
        if self.sim.time != self.clock_sent:
            self.clock_sent = self.sim.time
            self.pub_clock.publish(messages.to_clock(self.sim.time))

    def spin(self):
        self._publish_clock()
        if self.synchronous:
            self._wait_for_stack()
        wall0, sim0 = time.monotonic(), self.sim.time
        while not rospy.is_shutdown():
            if self.paused:
                self._publish_clock()  # the stack sees the time it stopped at
                time.sleep(0.01)
                wall0, sim0 = time.monotonic(), self.sim.time
                continue
            out = self.sim.step(until=self.gate.until())
            if self.sim.k % self.clock_every == 0:
                self._publish_clock()
            self._publish(out)
            if self.synchronous:
                held = self._wait_for_map(out.get('scan'))
                if self._wait_for_late() or held:
                    wall0, sim0 = time.monotonic(), self.sim.time
            if self.rtf > 0:
                ahead = wall0 + (self.sim.time - sim0) / self.rtf - time.monotonic()
                if ahead > 0:
                    time.sleep(ahead)
                elif ahead < -1.0:  # cannot keep up: do not try to catch up later
                    wall0, sim0 = time.monotonic(), self.sim.time

    def _wait_for_stack(self):
        """Synchronous mode: the clock starts once every ~sync_wait_for topic has a publisher.

        Nothing holds the clock before the stack's first map, and a stack still loading (the
        classifier refits its forest on another scikit-learn: 30 s) cannot keep up with it.
        """
        wanted = set(rospy.resolve_name(t) for t in self.sync_wait_for)
        deadline = time.monotonic() + self.sync_startup_timeout
        while wanted and not rospy.is_shutdown():
            try:
                wanted -= set(t for t, _ in rospy.get_published_topics())
            except Exception as e:  # the master is going away: shutdown follows
                rospy.logwarn_throttle(5.0, 'bullet_sim: cannot ask the master: %s' % e)
            if not wanted:
                break
            if time.monotonic() > deadline:
                rospy.logwarn('bullet_sim: no publisher of %s within %.0f s (wall); starting the '
                              'clock anyway', ' '.join(sorted(wanted)), self.sync_startup_timeout)
                break
            time.sleep(0.2)

    def _wait_for_map(self, scan):
        """Synchronous mode, after each step: True when it held the clock for a map."""
        start = self.gate.map_due(scan, self.sim.time)
        if start is None:
            return False
        self._publish_clock()  # the stack sees the time it is held at
        if not self.gate.wait_for_map(start, rospy.is_shutdown):
            rospy.logwarn('bullet_sim: no map of the 3D scan of %.3f s within %.1f s (wall); '
                          'running on', start, self.gate.timeout)
        return True

    def _wait_for_late(self):
        """Synchronous mode, after each step: True when it held the clock for a late node."""
        if not self.gate.late(self.sim.time):
            return False
        self._publish_clock()
        late = self.gate.wait_for_late(self.sim.time, rospy.is_shutdown)
        if late:
            rospy.logwarn('bullet_sim: no %s after sim time %.3f s within %.1f s (wall); '
                          'running on without waiting for it', ' or '.join(late),
                          self.sim.time - self.gate.max_lag, self.gate.timeout)
        return True

    def close(self):
        if self.synchronous:
            h = self.gate.map_holds
            rospy.loginfo('bullet_sim: synchronous: %d holds, %.1f s wall held in all (%.0f ms '
                          'each), %d timeouts, at sim time %.1f s', h.holds, h.held,
                          1000.0 * h.held / max(h.holds, 1), h.timeouts, self.sim.time)
            h = self.gate.lag_holds
            rospy.loginfo('bullet_sim: synchronous: %d holds for late odom or cmd_vel, %.1f s '
                          'wall held in all, %d timeouts', h.holds, h.held, h.timeouts)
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
    except (WorldError, ValueError, OSError, LookupError, RuntimeError) as e:
        rospy.logfatal('bullet_sim: %s', e)
        raise SystemExit(1)
    try:
        node.spin()
    except RuntimeError as e:  # the simulator process died
        rospy.logfatal('bullet_sim: %s', e)
        raise SystemExit(1)
    finally:
        node.close()


if __name__ == '__main__':
    main()
