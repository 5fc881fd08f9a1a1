#!/usr/bin/env python3
"""ROS wrapper of the Andabata simulator: parameters in, sensor messages and /clock out."""
import signal
import threading
import time

import diagnostic_updater
import rospy
from andabata_msgs.msg import PolarTraversabilityMap
from andabata_msgs.srv import SetPose, SetPoseResponse
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_srvs.srv import SetBool, SetBoolResponse

from andabata_bullet_sim import config, messages
from andabata_bullet_sim.clock_gate import ClockGate
from andabata_bullet_sim.drive import MotorDriver
from andabata_bullet_sim.sim_process import SimulatorProcess
from andabata_bullet_sim.stepping import SteppingLoop
from andabata_bullet_sim.tcp_nodelay import advertise
from andabata_bullet_sim.wall_time import Pacer, SimulatorStatus, wait_for_topics
from andabata_bullet_sim.world import WorldError, load_world


class BulletSimNode:
    def __init__(self):
        p = config.node_parameters(rospy.get_param)
        world = load_world(p.world)
        start = config.load_mission_start(p.mission) if p.mission else None
        sim_cfg = config.load_sim_config(p.sim_config)
        # The core steps in a process of its own while this one publishes.
        self.sim = SimulatorProcess(world, p.urdf, config.load_robot_config(p.robot_config),
                                    sim_cfg, seed=p.seed, labels=p.publish_labels, noise=p.noise,
                                    start=start, ahead=sim_cfg['process']['steps_ahead'])
        d = world.datum
        rospy.set_param('~datum', {'latitude': d['latitude'], 'longitude': d['longitude'],
                                   'altitude': d['altitude']})
        # Synchronous mode (clock_gate.py): the clock waits for the stack's maps and answers.
        sync = sim_cfg['sync']
        timeout = float(sync['timeout']) if p.sync_timeout is None else p.sync_timeout
        self.gate = ClockGate(float(sync['run_on']), float(sync['max_lag']), timeout,
                              self.sim.scan_period) if p.synchronous else None
        # Topics the stack must publish before the clock starts.
        self.sync_wait_for = p.sync_wait_for
        self.sync_startup_timeout = float(sync['startup_timeout'])
        pubs = advertise(messages.topics(p.publish_labels), p.publish_queue)
        self.loop = SteppingLoop(self.sim, Pacer(p.real_time_factor), self.gate,
                                 lambda topic, msg: pubs[topic].publish(msg), p.publish_labels)
        self.driver = MotorDriver(float(sim_cfg['physics']['cmd_conflict_window']),
                                  self.sim.command, lambda: self.sim.time)
        rospy.Subscriber('cmd_vel', Twist, self._on_cmd, queue_size=1, tcp_nodelay=True)
        if self.gate:
            rospy.Subscriber('traversability_map', PolarTraversabilityMap, self._on_map,
                             queue_size=10, tcp_nodelay=True)
            rospy.Subscriber('odom', Odometry, self._on_odom, queue_size=1, tcp_nodelay=True)
        rospy.Service('~set_pose', SetPose, self._on_set_pose)
        rospy.Service('~pause', SetBool, self._on_pause)
        rospy.loginfo('bullet_sim: world %s (%s), real_time_factor %g, synchronous %s, labels %s',
                      p.world, world.name, p.real_time_factor, p.synchronous, p.publish_labels)
        self.diag = diagnostic_updater.Updater()
        self.diag.setHardwareID('andabata')
        self.diag.add('simulator', self.diagnose)
        self.status = SimulatorStatus(time.monotonic(), self.sim.time, p.real_time_factor,
                                      self.gate)
        # On wall time: a held clock must not hold the simulator's own diagnostics.
        threading.Thread(target=self._diagnostics, daemon=True).start()

    def _diagnostics(self):
        while not rospy.is_shutdown():
            time.sleep(float(rospy.get_param('~diagnostic_period', 1.0)))
            self.diag.force_update()

    def diagnose(self, stat):
        warn, text, values = self.status.report(time.monotonic(), self.sim.time,
                                                self.loop.paused)
        stat.summary(DiagnosticStatus.WARN if warn else DiagnosticStatus.OK, text)
        for name, value in values:
            stat.add(name, value)

    # --- callbacks ------------------------------------------------------------------------
    def _on_cmd(self, msg):
        # rospy's documented connection header names the publishing node (fault_cmd_vel_flood
        # .test fails if it stops doing so: it expects both names in the error).
        source = msg._connection_header.get('callerid', '')
        if self.gate and self.driver.answers_for_stack(source):
            now = self.sim.time
            self.gate.answer('cmd_vel', now, now)
        error, warning = self.driver.on_command(source, msg.linear.x, msg.angular.z)
        if error:
            rospy.logerr_throttle(2.0, 'bullet_sim: ' + error)
        if warning:
            rospy.logwarn('bullet_sim: ' + warning)

    def _on_map(self, msg):
        self.gate.on_map(msg.map_index, msg.scan_stamp.to_sec())

    def _on_odom(self, msg):
        self.gate.answer('odom', msg.header.stamp.to_sec(), self.sim.time)

    def _on_set_pose(self, req):
        ok, text = self.sim.reset_pose(req.x, req.y, req.yaw)
        return SetPoseResponse(success=ok, message=text)

    def _on_pause(self, req):
        self.loop.paused = bool(req.data)
        return SetBoolResponse(success=True, message='paused' if self.loop.paused else 'running')

    def spin(self):
        self.loop.publish_clock()
        if self.gate:
            self._wait_for_stack()
        self.loop.run(rospy.is_shutdown, lambda text: rospy.logwarn('bullet_sim: %s', text))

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
        if self.gate:
            for line in self.gate.summary(self.sim.time):
                rospy.loginfo('bullet_sim: %s', line)
        self.sim.close()


def main():
    rospy.init_node('bullet_sim', disable_signals=True)

    def on_signal(signum, _frame):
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
