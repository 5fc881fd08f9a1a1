#!/usr/bin/env python3
"""fault_injector: a relay between the drivers and the stack that drops, delays, corrupts,
offsets or rotates messages, floods a topic as a second publisher, and kills nodes, on a
schedule in sim time (andabata_bringup.faults).

Each topic T of ~topics is read from `faults/in/T` and republished on `T` (mission.launch
remaps the simulator's sensor topics there when its `faults` argument names a schedule file).
~schedule_file: the YAML schedule. Messages pass unchanged outside the faults' windows.
The sim time the schedule counts from (the first clock, or the first motion on its start_on
topic) is published, latched, on `faults/origin` (std_msgs/Time) for the tests and the bag.
"""
import heapq
import itertools
import sys
import threading
import time

import rosnode
import rospy
import yaml
from geometry_msgs.msg import Twist
from roslib.message import get_message_class
from std_msgs.msg import Time

from andabata_bringup.faults import ScheduleError, apply_fault, load_schedule
from andabata_bullet_sim.tcp_nodelay import advertise


def driver_classes(topics):
    """{T: message class} of each faults/in/T, once its driver has advertised it."""
    classes = {}
    while len(classes) < len(topics) and not rospy.is_shutdown():
        advertised = dict(rospy.get_published_topics())
        for t in topics:
            kind = advertised.get(rospy.resolve_name('faults/in/' + t))
            if kind and t not in classes:
                classes[t] = get_message_class(kind)
        missing = [t for t in topics if t not in classes]
        if missing:
            rospy.loginfo_throttle(10.0, 'fault_injector: waiting for drivers of %s'
                                   % ['faults/in/' + t for t in missing])
            time.sleep(0.2)
    return classes


class FaultInjector:

    def __init__(self):
        path = rospy.get_param('~schedule_file')
        with open(path) as f:
            self.schedule = load_schedule(yaml.safe_load(f))
        topics = list(rospy.get_param('~topics'))
        unknown = sorted(set(self.schedule.topics()) - set(topics))
        if unknown:
            raise ScheduleError('%s: topics %s are not relayed (~topics: %s)'
                                % (path, unknown, topics))
        self.lock = threading.Lock()
        self.origin_pub = rospy.Publisher('faults/origin', Time, queue_size=1, latch=True)
        self.origin_sent = False
        self.bad_faults = set()   # faults whose field the message type does not have
        self.delayed = []         # heap of (release time [s], order, topic, message)
        self.order = itertools.count()
        # Publishers of the type the drivers advertise, before the first message comes: a
        # publisher made on the first message loses the next few while its subscribers connect.
        # Published as the simulator does (no queues, Nagle off) and read without a queue limit:
        # a relay that stalls under load slows the driver down instead of losing the oldest
        # messages (16 joint_states lost with queues of 50 on a loaded CI machine).
        classes = driver_classes(topics)
        self.pubs = advertise([(t, c, None) for t, c in classes.items()], publish_queue=0)
        self.subs = [rospy.Subscriber('faults/in/' + t, c, self.on_message, callback_args=t,
                                      queue_size=None) for t, c in classes.items()]
        self.flood_pubs = {t: rospy.Publisher(t, Twist, queue_size=10)
                           for t in self.schedule.flood_topics()}
        if self.schedule.start_on:
            self.subs.append(rospy.Subscriber(self.schedule.start_on, Twist, self.on_command,
                                              queue_size=10))
        self.timer = rospy.Timer(rospy.Duration(0.005), self.on_timer, reset=True)
        rospy.loginfo('fault_injector: %d faults on %s, times from %s'
                      % (len(self.schedule.faults), topics,
                         'the first motion on ' + self.schedule.start_on
                         if self.schedule.start_on else 'the first clock'))

    def on_command(self, msg):
        with self.lock:
            self.schedule.on_command(rospy.Time.now().to_sec(), msg)
        self.elapsed()

    def elapsed(self):
        """Schedule time [s] now; None before its origin (published once when it comes)."""
        now = rospy.Time.now()
        with self.lock:
            self.schedule.on_clock(now.to_sec())
            origin = self.schedule.origin
            announce = origin is not None and not self.origin_sent
            self.origin_sent |= announce
        if origin is None:
            return None
        if announce:
            rospy.loginfo('fault_injector: the schedule starts at %.3f s (sim)' % origin)
            self.origin_pub.publish(Time(data=rospy.Time.from_sec(origin)))
        return now.to_sec() - origin

    def on_message(self, msg, topic):
        t = self.elapsed()
        delay = 0.0
        for fault in (self.schedule.for_message(topic, t) if t is not None else []):
            if fault.action == 'drop':
                return
            if fault.action == 'delay':
                delay = max(delay, fault.delay)
            elif fault not in self.bad_faults:
                try:
                    apply_fault(msg, fault)
                except (AttributeError, ValueError) as err:  # ValueError: a zero quaternion
                    rospy.logerr('fault_injector: %s: fault ignored' % err)
                    self.bad_faults.add(fault)
        if delay > 0.0:
            with self.lock:
                heapq.heappush(self.delayed, (t + delay, next(self.order), topic, msg))
        else:
            self.publish(topic, msg)

    def publish(self, topic, msg):
        try:
            self.pubs[topic].publish(msg)
        except Exception as err:  # a corrupted value the message type cannot carry
            rospy.logerr_throttle(5.0, 'fault_injector: cannot send the corrupted %s: %s'
                                  % (topic, err))

    def on_timer(self, _event):
        t = self.elapsed()
        if t is None:
            return
        with self.lock:
            due = []
            while self.delayed and self.delayed[0][0] <= t:
                due.append(heapq.heappop(self.delayed))
        for _, _, topic, msg in due:
            self.publish(topic, msg)
        for fault in self.schedule.due_floods(t):
            msg = Twist()
            try:
                apply_fault(msg, fault)
            except AttributeError as err:
                rospy.logerr_throttle(5.0, 'fault_injector: %s: flood not sent' % err)
                continue
            self.flood_pubs[fault.topic].publish(msg)
        for fault in self.schedule.due_kills(t):
            rospy.logwarn('fault_injector: killing %s at %.1f s' % (fault.node, t))
            rosnode.kill_nodes([fault.node])


def main():
    rospy.init_node('fault_injector')
    try:
        FaultInjector()
    except (KeyError, OSError, yaml.YAMLError, ScheduleError) as err:
        rospy.logfatal('fault_injector: %s' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
