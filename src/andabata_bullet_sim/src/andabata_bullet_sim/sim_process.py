"""The simulator core in a process of its own (no ROS).

The ROS node builds, serialises and sends ~300 messages per simulated second. In one Python
process that work and the physics take turns under one lock (the GIL); here the Simulator
steps in a child process while the caller publishes the readings of the steps before: two
cores instead of one. Requests are served in order, so a command or a pose reset takes effect
after the steps already asked for (at most `ahead` of them).
"""
import queue
import signal
import socket
import subprocess
import sys
import threading
from multiprocessing.connection import Connection

from andabata_bullet_sim.simulator import Simulator


def _serve(conn, args, kwargs):
    """Child: builds the Simulator, then answers requests until the pipe closes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides when to stop
    try:
        sim = Simulator(*args, **kwargs)
    except Exception as e:  # the parent reports it, and what was wrong
        conn.send(('error', '%s: %s' % (type(e).__name__, e)))
        return
    conn.send(('ready', {'rate': sim.rate, 'scan_period': sim.scan_period, 'cfg': sim.cfg,
                         'k': sim.k}))
    try:
        while True:
            name, call_args = conn.recv()
            if name == 'step':
                out = sim.step()
                conn.send(('step', sim.k, out))
            elif name == 'close':
                break
            else:
                conn.send(('reply', None, getattr(sim, name)(*call_args)))
    except (EOFError, OSError):  # the parent closed the pipe or went away
        pass
    finally:
        sim.close()


class SimulatorProcess:
    """Simulator(*args, **kwargs) in a child process, with the Simulator's interface for a
    caller that steps it: step() returns the readings of the next step and asks for more so
    that `ahead` are always being computed (never past `until`, a sim time [s])."""

    def __init__(self, *args, ahead=4, **kwargs):
        # A fresh interpreter (not a fork of the caller's threads, nor multiprocessing's spawn,
        # which runs the caller's main script again).
        mine, child = socket.socketpair()
        self._proc = subprocess.Popen([sys.executable, '-m', __name__, str(child.fileno())],
                                      pass_fds=(child.fileno(),))
        child.close()
        self._conn = Connection(mine.detach())
        self._conn.send((args, kwargs))
        try:
            kind, info = self._conn.recv()
        except EOFError:
            raise RuntimeError('the simulator process exited while starting (code %s)'
                               % self._proc.wait())
        if kind == 'error':
            self._proc.wait()
            raise ValueError(info)
        self.rate, self.scan_period, self.cfg, self.k = (info['rate'], info['scan_period'],
                                                         info['cfg'], info['k'])
        self.dt = 1.0 / self.rate
        self.ahead = ahead
        self.asked = 0                    # steps asked for and not returned yet
        self._send = threading.Lock()     # callbacks send from other threads
        self._calls = threading.Lock()    # one call (request and answer) at a time
        self._steps = queue.Queue()
        self._replies = queue.Queue()
        self._gone = None                 # RuntimeError once the child has ended
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    @property
    def time(self):
        """Sim time [s] of the last step returned."""
        return self.k * self.dt

    def _request(self, name, *args):
        if self._gone is not None:
            raise self._gone
        with self._send:
            try:
                self._conn.send((name, args))
            except OSError:  # the child has ended (broken pipe): the reader names its exit code
                self._reader.join(2.0)
                raise self._gone or RuntimeError('the simulator process ended')

    def _read(self):
        try:
            while True:
                kind, key, value = self._conn.recv()
                (self._steps if kind == 'step' else self._replies).put((key, value))
        except (EOFError, OSError):
            try:
                code = self._proc.wait(1.0)
            except subprocess.TimeoutExpired:
                code = None
            self._gone = RuntimeError('the simulator process ended (exit code %s)' % code)
            self._steps.put(self._gone)
            self._replies.put(self._gone)

    def _call(self, name, *args):
        with self._calls:
            self._request(name, *args)
            answer = self._replies.get()
        if isinstance(answer, RuntimeError):
            raise answer
        return answer[1]

    def step(self, until=None):
        """Readings {name: value} of the next step (as Simulator.step). Asks ahead no further
        than `until` [s] of sim time (a hold of the clock), but always for the next step."""
        while not self.asked or self.asked < self.ahead and (
                until is None or (self.k + self.asked + 1) * self.dt <= until + 1e-9):
            self._request('step')
            self.asked += 1
        item = self._steps.get()
        if isinstance(item, RuntimeError):
            raise item
        self.asked -= 1
        self.k, out = item
        return out

    def command(self, v, w):
        return self._call('command', v, w)

    def reset_pose(self, x, y, yaw):
        return self._call('reset_pose', x, y, yaw)

    def close(self, timeout=10.0):
        try:
            self._request('close')
        except (OSError, RuntimeError):  # already gone
            pass
        try:
            self._proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self._proc.terminate()
            self._proc.wait()
        self._conn.close()


if __name__ == '__main__':
    _conn = Connection(int(sys.argv[1]))
    _serve(_conn, *_conn.recv())
