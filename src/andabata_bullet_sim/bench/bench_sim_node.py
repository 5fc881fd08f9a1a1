#!/usr/bin/env python3
"""Benchmark of the whole bullet_sim node: real-time factor with every topic subscribed.

.venv/bin/python3 src/andabata_bullet_sim/bench/bench_sim_node.py --out FILE
(ROS environment sourced, as `make bench` does) starts its own master on a free port, the node
on the default world with real_time_factor 0 and labels on, subscribes to every topic it
publishes (raw bytes, no deserialisation: the cost measured is the node's) and writes
{"sim.rtf_node": ..., "sim.rtf_node_queued": ...}: medians over windows of simulated over
wall time, as launched (no publisher queues) and, the baseline, with ~publish_queue -1
(rospy's queue per connection).
Unlike bench_sim.py this includes building, serialising and sending the messages.
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import rospy
from rosgraph_msgs.msg import Clock

TOPICS = ('scan', 'joint_states', 'imu/data', 'gps/fix', 'ground_truth/odom',
          'ground_truth/scan_labels', 'ground_truth/collisions')


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def measure(args, env, extra):
    """Real-time factor of one run of the node, with rosrun arguments extra."""
    node = subprocess.Popen(
        ['rosrun', 'andabata_bullet_sim', 'bullet_sim_node.py', '_real_time_factor:=0',
         '_publish_labels:=true'] + extra, env=env, stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        subs = [rospy.Subscriber(t, rospy.AnyMsg, lambda _m: None, queue_size=100)
                for t in TOPICS]
        clock = {'t': -1.0}
        subs.append(rospy.Subscriber('/clock', Clock, lambda m: clock.update(t=m.clock.to_sec()),
                                     queue_size=100))
        deadline = time.monotonic() + 120.0
        while clock['t'] < 2.0:  # the node is up and subscribed to
            if time.monotonic() > deadline or node.poll() is not None:
                raise SystemExit('bench_sim_node: the simulator did not start')
            time.sleep(0.05)
        rtf = []
        for _ in range(args.repeats):
            w0, s0 = time.monotonic(), clock['t']
            time.sleep(args.seconds)
            rtf.append((clock['t'] - s0) / (time.monotonic() - w0))
        for s in subs:
            s.unregister()
    finally:
        stop(node)
    return round(float(np.median(rtf)), 2)


def stop(proc):
    os.killpg(proc.pid, signal.SIGINT)
    try:
        proc.wait(10.0)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--out', required=True)
    ap.add_argument('--seconds', type=float, default=8.0, help='wall time per window')
    ap.add_argument('--repeats', type=int, default=3)
    args = ap.parse_args()
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOSTNAME='localhost')
    os.environ.update(env)
    master = subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        time.sleep(3.0)
        subprocess.run(['rosparam', 'set', 'use_sim_time', 'true'], env=env, check=True)
        rospy.init_node('bench_sim_node', anonymous=True, disable_signals=True)
        result = {'sim.rtf_node': measure(args, env, []),
                  'sim.rtf_node_queued': measure(args, env, ['_publish_queue:=-1'])}
        rospy.signal_shutdown('done')
    finally:
        stop(master)
    with open(args.out, 'w') as f:
        json.dump(result, f)
    print(json.dumps(result))


if __name__ == '__main__':
    sys.exit(main())
