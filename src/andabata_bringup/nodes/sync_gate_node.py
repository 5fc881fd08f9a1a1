#!/usr/bin/env python3
"""sync_gate: releases the synchronous simulator when every levelled scan has its first map.

Subscribes points/levelled (header only) and traversability_map; while the stack has caught up
it publishes std_msgs/Empty on ~release (default topic sync/release) every `period` wall
seconds; the simulator's sync_topic points there (mission.launch). See andabata_bringup.sync_gate.
"""
import struct
import threading
import time

import rospy
from andabata_msgs.msg import PolarTraversabilityMap
from std_msgs.msg import Empty

from andabata_bringup.sync_gate import SyncGate


def header_stamp(buff):
    """Header stamp [s] of a serialised message that starts with std_msgs/Header."""
    _, secs, nsecs = struct.unpack_from('<III', buff, 0)
    return secs + nsecs * 1e-9


def main():
    rospy.init_node('sync_gate')
    period = float(rospy.get_param('~period', 0.01))     # [s] wall between release messages
    gate = SyncGate(give_up=float(rospy.get_param('~give_up', 5.0)))  # [s] wall
    lock = threading.Lock()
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
    given_up = 0
    # Wall-clock loop: the clock it guards is exactly what may be standing still.
    while not rospy.is_shutdown():
        with lock:
            ok = gate.caught_up(time.monotonic())
            if gate.given_up > given_up:
                given_up = gate.given_up
                rospy.logwarn('sync_gate: gave up waiting for the map of a scan (%d so far)',
                              given_up)
        if ok:
            pub.publish(Empty())
        time.sleep(period)


if __name__ == '__main__':
    main()
