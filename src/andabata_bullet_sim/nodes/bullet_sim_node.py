#!/usr/bin/env python3
"""ROS wrapper of the Andabata simulator: parameters in, sensor messages and /clock out."""
import math
import signal
import threading
import time
import warnings

import diagnostic_updater
import rospy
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
from andabata_bullet_sim.tcp_nodelay import NoDelayListener
from andabata_bullet_sim.world import WorldError, load_world

# topic, type, queue size when rospy's queues are asked for (~publish_queue < 0)
TOPICS = [('/clock', Clock, 10), ('scan', LaserScan, 50), ('joint_states', JointState, 50),
          ('imu/data', Imu, 50), ('imu/mag', MagneticField, 50), ('gps/fix', NavSatFix, 10),
          ('ground_truth/odom', Odometry, 50), ('ground_truth/collisions', Marker, 50),
          ('ground_truth/scan_labels', ScanLabels, 50)]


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
        start = config.load_mission_start(mission) if mission else None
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
        # down. < 0: rospy's queue per connection, sized in TOPICS (N > 0: N for all): a slow
        # subscriber loses the oldest messages instead, but every message then costs a thread
        # hand-off per connection, ~50 us of CPU (half the simulator's time in a mission).
        pq = int(rospy.get_param('~publish_queue', 0))

        nodelay = NoDelayListener()
        self.pubs = {}
        for topic, msg_type, queue_size in TOPICS:
            if topic == 'ground_truth/scan_labels' and not self.labels:
                continue
            with warnings.catch_warnings():  # rospy warns of queue_size None, wanted with 0
                warnings.simplefilter('ignore', SyntaxWarning)
                pub = rospy.Publisher(topic, msg_type, subscriber_listener=nodelay,
                                      queue_size=queue_size if pq < 0 else (pq or None))
            nodelay.publishers[pub.resolved_name] = pub
            self.pubs[topic] = pub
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
    def _publish_clock(self):
        if self.sim.time != self.clock_sent:
            self.clock_sent = self.sim.time
            self.pubs['/clock'].publish(messages.to_clock(self.sim.time))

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
            for topic, msg in messages.to_messages(self.sim.time, out, self.sim.cfg, self.labels):
                self.pubs[topic].publish(msg)
            if self.synchronous and self.gate.hold_after_step(
                    out.get('scan'), self.sim.time, self._publish_clock, rospy.is_shutdown,
                    lambda text: rospy.logwarn('bullet_sim: %s', text)):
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
