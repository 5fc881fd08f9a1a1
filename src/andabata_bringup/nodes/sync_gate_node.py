#!/usr/bin/env python3
"""sync_gate: keeps the simulator in step with the stack (synchronous missions).

~mode pause: pauses bullet_sim (its ~pause service) `~delay` sim seconds after each
half turn of the scanner until that scan is classified, so classified clouds reach navigation at
the same sim time whatever the machine's load (andabata_bringup.sync_gate.PauseGate).
~mode release (default): publishes std_msgs/Empty on sync/release, the simulator's sync topic,
while every assembled scan has its first map (SyncGate: the simulator runs at most one scan
ahead).
"""
import struct
import threading
import time

import rospy
from andabata_msgs.msg import PolarTraversabilityMap
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Empty
from std_srvs.srv import SetBool

from andabata_bringup.sync_gate import PauseGate, SyncGate


def header_stamp(buff):
    """Header stamp [s] of a serialised message that starts with std_msgs/Header."""
    _, secs, nsecs = struct.unpack_from('<III', buff, 0)
    return secs + nsecs * 1e-9


def run_release(lock, period, give_up):
    gate = SyncGate(give_up=give_up)
    pub = rospy.Publisher('sync/release', Empty, queue_size=1)

    def on_cloud(msg):
        with lock:
            gate.on_cloud(header_stamp(msg._buff), time.monotonic())

    def on_map(msg):
        if msg.map_index == 0:
            with lock:
                gate.on_map(msg.scan_stamp.to_sec())

    rospy.Subscriber('points/levelled', rospy.AnyMsg, on_cloud, queue_size=5)
    rospy.Subscriber('traversability_map', PolarTraversabilityMap, on_map, queue_size=10)
    # Wall-clock loop: the clock it guards is exactly what may be standing still.
    while not rospy.is_shutdown():
        with lock:
            ok = gate.caught_up(time.monotonic())
        if ok:
            pub.publish(Empty())
        time.sleep(period)


def run_pause(lock, period, give_up):
    gate = PauseGate(delay=float(rospy.get_param('~delay', 0.1)), give_up=give_up)
    joint = rospy.get_param('~joint', 'laser_rotation')
    service = rospy.get_param('~pause_service', 'bullet_sim/pause')
    rospy.wait_for_service(service)
    pause = rospy.ServiceProxy(service, SetBool)

    def on_clock(msg):
        with lock:
            gate.on_clock(msg.clock.to_sec())

    def on_joints(msg):
        if joint in msg.name:
            with lock:
                gate.on_joint(msg.header.stamp.to_sec(), msg.position[msg.name.index(joint)])

    def on_classified(msg):
        with lock:
            gate.on_classified(header_stamp(msg._buff))

    rospy.Subscriber('/clock', Clock, on_clock, queue_size=10, tcp_nodelay=True)
    rospy.Subscriber('joint_states', JointState, on_joints, queue_size=20, tcp_nodelay=True)
    rospy.Subscriber('points/classified', rospy.AnyMsg, on_classified, queue_size=5,
                     tcp_nodelay=True)
    paused = False
    given_up = 0
    while not rospy.is_shutdown():
        with lock:
            want = gate.should_pause(time.monotonic())
            if gate.given_up > given_up:
                given_up = gate.given_up
                rospy.logwarn('sync_gate: a scan not classified within %.0f s; simulator let go '
                              '(%d so far)', gate.give_up, given_up)
        if want != paused:
            try:
                pause(want)
                paused = want
            except (rospy.ServiceException, rospy.ROSInterruptException) as err:
                if rospy.is_shutdown():
                    break
                rospy.logwarn_throttle(5.0, 'sync_gate: %s failed: %s' % (service, err))
        time.sleep(period)


def main():
    rospy.init_node('sync_gate')
    mode = rospy.get_param('~mode', 'release')
    period = float(rospy.get_param('~period', 0.002))    # [s] wall between checks
    give_up = float(rospy.get_param('~give_up', 5.0))    # [s] wall
    lock = threading.Lock()
    if mode == 'pause':
        run_pause(lock, period, give_up)
    elif mode == 'release':
        run_release(lock, max(period, 0.01), give_up)
    else:
        rospy.logfatal("sync_gate: ~mode must be 'pause' or 'release', got %r", mode)
        raise SystemExit(2)


if __name__ == '__main__':
    main()
