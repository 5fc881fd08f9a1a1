#!/usr/bin/env python3
"""fault_injector: a relay between the drivers and the stack that drops, delays, corrupts or
offsets messages, and kills nodes, on a schedule in sim time (andabata_bringup.faults).

Each topic T of ~topics is read from `faults/in/T` and republished on `T` (mission.launch
remaps the simulator's sensor topics there when its `faults` argument names a schedule file).
~schedule_file: the YAML list of faults. Messages pass unchanged outside the faults' windows.
"""
import heapq
import itertools
import sys
import threading

import rosnode
import rospy
import yaml
from roslib.message import get_message_class

from andabata_bringup.faults import FaultSchedule, ScheduleError, apply_fault, parse_schedule


class FaultInjector:

    def __init__(self):
        path = rospy.get_param('~schedule_file')
        with open(path) as f:
            self.schedule = FaultSchedule(parse_schedule(yaml.safe_load(f)))
        topics = list(rospy.get_param('~topics'))
        unknown = sorted(set(self.schedule.topics()) - set(topics))
        if unknown:
            raise ScheduleError('%s: topics %s are not relayed (~topics: %s)'
                                % (path, unknown, topics))
        self.lock = threading.Lock()
        self.t0 = None
        self.pubs = {}
        self.bad_faults = set()   # faults whose field the message type does not have
        self.delayed = []         # heap of (release time [s], order, topic, message)
        self.order = itertools.count()
        self.subs = [rospy.Subscriber('faults/in/' + t, rospy.AnyMsg, self.on_message,
                                      callback_args=t, queue_size=50) for t in topics]
        self.timer = rospy.Timer(rospy.Duration(0.005), self.on_timer, reset=True)
        rospy.loginfo('fault_injector: %d faults on %s' % (len(self.schedule.faults), topics))

    def elapsed(self):
        """Sim time [s] since the first nonzero clock this node saw; None before it."""
        now = rospy.Time.now()
        if self.t0 is None and not now.is_zero():
            self.t0 = now
        return None if self.t0 is None else (now - self.t0).to_sec()

    def on_message(self, raw, topic):
        t = self.elapsed()
        msg_class = get_message_class(raw._connection_header['type'])
        msg = msg_class()
        msg.deserialize(raw._buff)
        with self.lock:
            if topic not in self.pubs:
                self.pubs[topic] = rospy.Publisher(topic, msg_class, queue_size=50)
        delay = 0.0
        for fault in (self.schedule.for_message(topic, t) if t is not None else []):
            if fault.action == 'drop':
                return
            if fault.action == 'delay':
                delay = max(delay, fault.delay)
            elif fault not in self.bad_faults:
                try:
                    apply_fault(msg, fault)
                except AttributeError as err:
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
