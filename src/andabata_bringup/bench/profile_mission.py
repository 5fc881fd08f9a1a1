#!/usr/bin/env python3
"""Where the CPU goes in a closed-loop mission: CPU seconds per sim second of every process.

    .venv/bin/python3 src/andabata_bringup/bench/profile_mission.py --out DIR [run_mission args]
    e.g. ... --out /tmp/prof --world W.yaml --mission M.yaml --rtf 0 --sync

Runs run_mission, samples /proc every second for the processes of that run (their command line
names DIR: roslaunch passes its log folder to every node), and prints, between "mission
started" and "stopping", each process's CPU time per sim second. Unlike the real-time factor,
that number hardly depends on what else the machine runs. Not a benchmark of `make bench`
(a profiling aid); the simulator's hold statistics are in DIR/roslaunch.log ("synchronous:").
"""
import argparse
import collections
import json
import os
import subprocess
import sys
import time

TICK = os.sysconf('SC_CLK_TCK')


def cpu_of_run(marker):
    """{pid: (name, CPU seconds)} of the processes whose command line contains marker, and of
    of their children (the simulator's core process, the master)."""
    procs = {}
    for pid in filter(str.isdigit, os.listdir('/proc')):
        try:
            with open('/proc/%s/cmdline' % pid) as f:
                words = f.read().split('\0')
            with open('/proc/%s/stat' % pid) as f:
                fields = f.read().rsplit(')', 1)[1].split()
        except OSError:
            continue  # gone meanwhile
        procs[pid] = (words, fields[1], (int(fields[11]) + int(fields[12])) / TICK)
    found = {}
    for pid, (words, _, cpu) in procs.items():
        if any(marker in w for w in words):
            name = next((w.split(':=', 1)[1] for w in words if w.startswith('__name:=')),
                        'run_mission' if any('run_mission' in w for w in words)
                        else os.path.basename(words[1] if len(words) > 1 else words[0]))
            found[pid] = (name, cpu)
    for pid, (words, ppid, cpu) in procs.items():
        if pid not in found and ppid in found:
            # python3 -m module / python3 script / program
            own = (words[2] if words[1:2] == ['-m'] else os.path.basename(words[1])
                   if len(words) > 1 and words[1].startswith('/') else os.path.basename(words[0]))
            found[pid] = ('%s (of %s)' % (own, found[ppid][0]), cpu)
    return found


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', required=True, help="run_mission's report folder")
    args, rest = parser.parse_known_args(argv)
    out = os.path.abspath(args.out)
    cmd = ['rosrun', 'andabata_bringup', 'run_mission', '--no-progress', '--out', out] + rest
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True)
    marks = {}
    for line in proc.stdout:
        sys.stdout.write(line)
        if 'mission started' in line:
            marks['start'] = (time.monotonic(), cpu_of_run(out))
        elif 'stopping...' in line and 'start' in marks:
            marks['end'] = (time.monotonic(), cpu_of_run(out))
    proc.wait()
    if 'end' not in marks:
        print('profile_mission: the mission never started', file=sys.stderr)
        return 1
    with open(os.path.join(out, 'metrics.json')) as f:
        sim = json.load(f)['duration_s']
    (w0, before), (w1, after) = marks['start'], marks['end']
    per_name = collections.Counter()
    for pid, (name, cpu) in after.items():
        per_name[name] += cpu - before.get(pid, (name, 0.0))[1]
    total = sum(per_name.values())
    print('mission: %.1f s wall, %.1f s sim (rtf %.2f), %.1f CPU s = %.3f CPU s per sim s; '
          'load %s' % (w1 - w0, sim, sim / (w1 - w0), total, total / sim,
                       ' '.join('%.2f' % v for v in os.getloadavg())))
    for name, cpu in per_name.most_common():
        print('%8.2f s %6.3f /sim s  %s' % (cpu, cpu / sim, name))
    return 0


if __name__ == '__main__':
    sys.exit(main())
