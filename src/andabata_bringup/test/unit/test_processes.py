import os
import signal
import socket
import subprocess
import sys
import time

import pytest

from andabata_bringup.processes import alive, free_port, stop_pid, wait_for_publishers


def test_a_free_port_can_be_bound():
    port = free_port()
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(('localhost', port))


def test_stop_pid_escalates_to_a_process_that_ignores_sigint():
    code = ('import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN); '
            'print(1, flush=True); time.sleep(60)')
    proc = subprocess.Popen([sys.executable, '-c', code], stdout=subprocess.PIPE)
    proc.stdout.readline()  # its handler is set
    assert alive(proc.pid)
    stop_pid(proc.pid, signal.SIGINT, timeout=0.5)
    assert not alive(proc.pid)
    assert proc.poll() is not None


def test_a_zombie_is_not_alive_ours_reaped_another_parents_read_from_proc():
    ours = subprocess.Popen([sys.executable, '-c', 'pass'])
    os.waitid(os.P_PID, ours.pid, os.WEXITED | os.WNOWAIT)  # exited, left a zombie
    assert not alive(ours.pid)
    with pytest.raises(ChildProcessError):  # reaped
        os.waitpid(ours.pid, os.WNOHANG)
    # A child that leaves a child of its own unreaped, as a busy roslaunch may.
    code = ('import os, sys, time; pid = os.fork()\n'
            'if pid == 0: os._exit(0)\n'
            'print(pid, flush=True); time.sleep(60)')
    parent = subprocess.Popen([sys.executable, '-c', code], stdout=subprocess.PIPE)
    try:
        grandchild = int(parent.stdout.readline())
        deadline = time.monotonic() + 10.0
        while state(grandchild) != 'Z' and time.monotonic() < deadline:
            time.sleep(0.01)
        assert state(grandchild) == 'Z' and not alive(grandchild)
        assert alive(parent.pid)
    finally:
        parent.kill()
        parent.wait()


def state(pid):
    with open('/proc/%d/stat' % pid) as f:
        return f.read().split(')')[-1].split()[0]


def test_waiting_for_publishers_ends_when_all_are_there_or_at_the_timeout():
    now = [0.0]
    published = [[], ['/a'], ['/a', '/b']]
    calls = []

    def topics():
        calls.append(now[0])
        return published[min(len(calls) - 1, 2)]

    def sleep(dt):
        now[0] += dt

    assert wait_for_publishers(topics, ['/a', '/b'], 10.0, clock=lambda: now[0],
                               sleep=sleep) == []
    assert len(calls) == 3
    assert wait_for_publishers(lambda: ['/a'], ['/a', '/c'], 1.0, clock=lambda: now[0],
                               sleep=sleep) == ['/c']
