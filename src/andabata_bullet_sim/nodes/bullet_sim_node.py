#!/usr/bin/env python3
"""ROS wrapper of the Andabata simulator: parameters in, sensor messages and /clock out."""
import math
import signal
import threading
import time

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
from andabata_bullet_sim.drive import CommandArbiter
from andabata_bullet_sim.sim_process import SimulatorProcess
from andabata_bullet_sim.tcp_nodelay import advertise
from andabata_bullet_sim.wall_time import Pacer, RateMeter, wait_for_topics
from andabata_bullet_sim.world import WorldError, load_world

# topic, type, queue size when rospy's queues are asked for (~publish_queue < 0, tcp_nodelay.py)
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
        rtf = float(rospy.get_param('~real_time_factor', 1.0))
        self.labels = bool(rospy.get_param('~publish_labels', False))
        self.synchronous = bool(rospy.get_param('~synchronous', False))
        seed = int(rospy.get_param('~seed', 0))
        noise = bool(rospy.get_param('~noise', True))
        if not (rtf >= 0 and math.isfinite(rtf)):
            raise ValueError('~real_time_factor must be >= 0, got %r' % rtf)
        self.pacer = Pacer(rtf)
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
        topics = [t for t in TOPICS if self.labels or t[0] != 'ground_truth/scan_labels']
        self.pubs = advertise(topics, int(rospy.get_param('~publish_queue', 0)))
        self.arbiter = CommandArbiter(float(self.sim.cfg['physics']['cmd_conflict_window']))
        rospy.Subscriber('cmd_vel', Twist, self._on_cmd, queue_size=1, tcp_nodelay=True)
        if self.synchronous:
            rospy.Subscriber('traversability_map', PolarTraversabilityMap, self._on_map,
                             queue_size=10, tcp_nodelay=True)
            rospy.Subscriber('odom', Odometry, self._on_odom, queue_size=1, tcp_nodelay=True)
        rospy.Service('~set_pose', SetPose, self._on_set_pose)
        rospy.Service('~pause', SetBool, self._on_pause)
        rospy.loginfo('bullet_sim: world %s (%s), real_time_factor %g, synchronous %s, labels %s',
                      world_path, world.name, rtf, self.synchronous, self.labels)
        self.diag = diagnostic_updater.Updater()
        self.diag.setHardwareID('andabata')
        self.diag.add('simulator', self.diagnose)
        self.rate_meter = RateMeter(time.monotonic(), self.sim.time)
        # On wall time: a held clock must not hold the simulator's own diagnostics.
        threading.Thread(target=self._diagnostics, daemon=True).start()

    def _diagnostics(self):
        while not rospy.is_shutdown():
            time.sleep(float(rospy.get_param('~diagnostic_period', 1.0)))
            self.diag.force_update()

    def diagnose(self, stat):
        """Real-time factor since the last update; WARN when the sync gate timed out since."""
        holds, lag = self.gate.map_holds, self.gate.lag_holds
        sim, rtf = self.sim.time, self.pacer.rtf
        rate, timed_out = self.rate_meter.report(time.monotonic(), sim,
                                                 holds.timeouts + lag.timeouts)
        stat.summary(DiagnosticStatus.WARN if timed_out else DiagnosticStatus.OK,
                     'sync gate timed out (stack too slow)' if timed_out else
                     'paused' if self.paused else 'running')
        stat.add('rtf', '%.2f' % rate)
        stat.add('rtf wanted', '%g' % rtf if rtf > 0 else 'as fast as possible')
        stat.add('sim time [s]', '%.1f' % sim)
        if self.synchronous:
            stat.add('sync: holds', holds.holds + lag.holds)
            stat.add('sync: wall time held [s]', '%.1f' % (holds.held + lag.held))
            stat.add('sync: timeouts', holds.timeouts + lag.timeouts)

    # --- callbacks ------------------------------------------------------------------------
    def _on_cmd(self, msg):
        now = self.sim.time
        if self.synchronous:
            self.gate.answer('cmd_vel', now, now)
        # rospy's documented connection header names the publishing node (fault_cmd_vel_flood
        # .test fails if it stops doing so: it expects both names in the error).
        conflict = self.arbiter.on_command(now, msg._connection_header.get('callerid', ''))
        if conflict:
            rospy.logerr_throttle(2.0, 'bullet_sim: cmd_vel from %d nodes within %g s (%s): the '
                                  'robot stops until one alone commands it' % (
                                      len(conflict), self.arbiter.window, ', '.join(conflict)))
            self.sim.command(0.0, 0.0)
            return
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
        self.pacer.restart(self.sim.time)
        while not rospy.is_shutdown():
            if self.paused:
                self._publish_clock()  # the stack sees the time it stopped at
                time.sleep(0.01)
                self.pacer.restart(self.sim.time)
                continue
            out = self.sim.step(until=self.gate.until())
            if self.sim.k % self.clock_every == 0:
                self._publish_clock()
            for topic, msg in messages.to_messages(self.sim.time, out, self.sim.cfg, self.labels):
                self.pubs[topic].publish(msg)
            if self.synchronous and self.gate.hold_after_step(
                    out.get('scan'), self.sim.time, self._publish_clock, rospy.is_shutdown,
                    lambda text: rospy.logwarn('bullet_sim: %s', text)):
                self.pacer.restart(self.sim.time)
            delay = self.pacer.delay(self.sim.time)
            if delay > 0:
                time.sleep(delay)

    def _wait_for_stack(self):
        """Synchronous mode: the clock starts once every ~sync_wait_for topic has a publisher.

        Nothing holds the clock before the stack's first map, and a stack still loading (the
        classifier refits its forest on another scikit-learn: 30 s) cannot keep up with it.
        """
        missing = wait_for_topics(
            [rospy.resolve_name(t) for t in self.sync_wait_for],
            lambda: [t for t, _ in rospy.get_published_topics()], self.sync_startup_timeout,
            rospy.is_shutdown,
            lambda e: rospy.logwarn_throttle(5.0, 'bullet_sim: cannot ask the master: %s' % e))
        if missing and not rospy.is_shutdown():
            rospy.logwarn('bullet_sim: no publisher of %s within %.0f s (wall); starting the '
                          'clock anyway', ' '.join(sorted(missing)), self.sync_startup_timeout)

    def close(self):
        if self.synchronous:
            for line in self.gate.summary(self.sim.time):
                rospy.loginfo('bullet_sim: %s', line)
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
