"""Runs run_mission for the rostests and reads what it left behind."""
import json
import os
import signal
import subprocess
import time

from andabata_bringup.launch_log import EVENTS_FILE, LaunchLog
from andabata_bringup.processes import alive


def command(args):
    return ['rosrun', 'andabata_bringup', 'run_mission', '--no-progress'] + list(args)


def metrics_of(out):
    path = os.path.join(out, 'metrics.json')
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return json.load(f)


def run_mission(args, timeout=900):
    """(exit code, metrics or None, console output) of one run."""
    proc = subprocess.run(command(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          timeout=timeout, universal_newlines=True)
    out = args[args.index('--out') + 1]
    return proc.returncode, metrics_of(out), proc.stdout


def start_mission(args, console):
    """run_mission in a session of its own, its output into the open file console."""
    return subprocess.Popen(command(args), stdout=console, stderr=subprocess.STDOUT,
                            start_new_session=True)


def launch_log(out):
    log = LaunchLog()
    try:
        with open(os.path.join(out, EVENTS_FILE)) as f:
            log.feed(f.read() + '\n')
    except FileNotFoundError:
        pass
    return log


def wait_for_process(out, name, timeout):
    """pid of the roslaunch process named name-N once roslaunch started it, else None."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for proc, pid in launch_log(out).started.items():
            if proc.rsplit('-', 1)[0] == name:
                return pid
        time.sleep(0.5)
    return None


def leftovers(out):
    """Processes roslaunch started for this run that are still alive."""
    return [pid for pid in launch_log(out).pids() if alive(pid)]


def wait_for_text(path, text, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            with open(path) as f:
                if text in f.read():
                    return True
        except FileNotFoundError:
            pass
        time.sleep(0.5)
    return False


def interrupt(proc):
    os.kill(proc.pid, signal.SIGINT)
