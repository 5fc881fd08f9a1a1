#!/usr/bin/env python3
"""Benchmark of the simulator core: real-time factor with every sensor on, points per half turn.

.venv/bin/python3 src/andabata_bullet_sim/bench/bench_sim.py --out FILE
writes {"sim.rtf_sensors": ..., "sim.points_per_half_turn": ..., ...}: medians over repeats,
headless, default world, the robot driving at 0.3 m/s on a gentle slalom, labels on.
sim.rtf_sensors is simulated time over wall time (the target: >= 10); sim.rtf_sensors_main_cpu
is over the CPU time of the process, a figure less disturbed by other load on the machine;
sim.rtf_physics_only is the baseline of the same run with the sensors off.
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'src'))
from andabata_bullet_sim import config, world  # noqa: E402
from andabata_bullet_sim.simulator import Simulator  # noqa: E402


def run(sim, seconds, sensors=True):
    steps = int(seconds * sim.rate)
    half_turns = {}
    w0, c0 = time.perf_counter(), time.process_time()
    for k in range(steps):
        t = sim.time
        sim.command(0.3, 0.25 * math.sin(0.2 * t))
        if sensors:
            out = sim.step()
            s = out.get('scan')
            if s is not None:
                half_turns[s.half_turn] = half_turns.get(s.half_turn, 0) + int(np.isfinite(s.ranges).sum())
        else:
            sim._physics_step()
            sim.k += 1
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    complete = [n for h, n in sorted(half_turns.items())][1:-1]  # drop the partial ends
    return seconds / wall, seconds / cpu, complete


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--out', required=True)
    ap.add_argument('--seconds', type=float, default=20.0)
    ap.add_argument('--repeats', type=int, default=3)
    args = ap.parse_args()
    w = world.load_world(config.DEFAULT_WORLD)
    sim = Simulator(w, config.DEFAULT_URDF, config.load_robot_config(), config.load_sim_config(),
                    labels=True)
    rtf, rtf_cpu, base, points = [], [], [], []
    for _ in range(args.repeats):
        sim.reset_pose(w.start['x'], w.start['y'], w.start['yaw'])
        r, rc, pts = run(sim, args.seconds)
        rtf.append(r)
        rtf_cpu.append(rc)
        points += pts
        sim.reset_pose(w.start['x'], w.start['y'], w.start['yaw'])
        base.append(run(sim, args.seconds / 2, sensors=False)[0])
    result = {'sim.rtf_sensors': round(float(np.median(rtf)), 2),
              'sim.rtf_sensors_main_cpu': round(float(np.median(rtf_cpu)), 2),
              'sim.rtf_physics_only': round(float(np.median(base)), 2),
              'sim.points_per_half_turn': int(np.median(points)) if points else 0}
    sim.close()
    with open(args.out, 'w') as f:
        json.dump(result, f)
    print(json.dumps(result))


if __name__ == '__main__':
    main()
