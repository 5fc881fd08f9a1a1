#!/usr/bin/env python3
"""Benchmark of the whole bullet_sim node: real-time factor with every topic subscribed.

.venv/bin/python3 src/andabata_bullet_sim/bench/bench_sim_node.py --out FILE
(ROS environment sourced, as `make bench` does) starts its own master on a free port, the node
on the default world with real_time_factor 0 and labels on, subscribes to every topic it
publishes (raw bytes, no deserialisation: the cost measured is the node's) and writes
{"sim.rtf_node": ...}: the median over windows of simulated over wall time. Unlike
bench_sim.py this includes building, serialising and sending the messages.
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--out', required=True)
    ap.add_argument('--seconds', type=float, default=8.0, help='wall time per window')
    ap.add_argument('--repeats', type=int, default=3)
    args = ap.parse_args()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % free_port(),
               ROS_HOSTNAME='localhost')
    os.environ.update(env)
    procs = [subprocess.Popen(['roscore', '-p', env['ROS_MASTER_URI'].rsplit(':', 1)[1]],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)]
    try:
        time.sleep(3.0)
        subprocess.run(['rosparam', 'set', 'use_sim_time', 'true'], env=env, check=True)
        procs.append(subprocess.Popen(
            ['rosrun', 'andabata_bullet_sim', 'bullet_sim_node.py', '_real_time_factor:=0',
             '_publish_labels:=true'], env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL, start_new_session=True))
        rospy.init_node('bench_sim_node', anonymous=True, disable_signals=True)
        for t in TOPICS:
            rospy.Subscriber(t, rospy.AnyMsg, lambda _m: None, queue_size=100)
        clock = {'t': -1.0}
        rospy.Subscriber('/clock', Clock, lambda m: clock.update(t=m.clock.to_sec()),
                         queue_size=100)
        deadline = time.monotonic() + 120.0
        while clock['t'] < 2.0:  # the node is up and subscribed to
            if time.monotonic() > deadline or procs[1].poll() is not None:
                raise SystemExit('bench_sim_node: the simulator did not start')
            time.sleep(0.05)
        rtf = []
        for _ in range(args.repeats):
            w0, s0 = time.monotonic(), clock['t']
            time.sleep(args.seconds)
            rtf.append((clock['t'] - s0) / (time.monotonic() - w0))
    finally:
        rospy.signal_shutdown('done')
        for p in reversed(procs):
            os.killpg(p.pid, signal.SIGINT)
            try:
                p.wait(10.0)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    result = {'sim.rtf_node': round(float(np.median(rtf)), 2)}
    with open(args.out, 'w') as f:
        json.dump(result, f)
    print(json.dumps(result))


if __name__ == '__main__':
    sys.exit(main())
