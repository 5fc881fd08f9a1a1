"""The processes one mission starts: its private master and roslaunch, and every node roslaunch
reported (launch_supervisor's events), stopped politely then firmly. No rospy inside.
"""
import os
import signal
import socket
import subprocess
import sys
import time
import uuid

from andabata_bringup.launch_log import EVENTS_FILE, LogFollower


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def alive(pid):
    """Whether process pid still runs. A zombie does not: one of our children is reaped, one of
    another parent (a node roslaunch started, not yet reaped by it) is told by /proc."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    # A zombie still answers kill(0).
    try:
        done, _ = os.waitpid(pid, os.WNOHANG)
        return done == 0
    except ChildProcessError:  # not ours
        pass
    try:
        with open('/proc/%d/stat' % pid) as f:
            return f.read().split(')')[-1].split()[0] != 'Z'
    except OSError:  # gone meanwhile
        return False


def stop_pid(pid, sig, timeout):
    """Sends sig to pid and waits up to timeout for it to go; escalates to SIGKILL."""
    for s in (sig, signal.SIGTERM, signal.SIGKILL):
        if not alive(pid):
            return
        try:
            os.kill(pid, s)
        except ProcessLookupError:
            return
        deadline = time.monotonic() + (timeout if s == sig else 5.0)
        while time.monotonic() < deadline and alive(pid):
            time.sleep(0.1)


class Processes:
    """The master and roslaunch this tool started, and every node roslaunch reported."""

    def __init__(self, out_dir, port, config):
        self.out_dir = out_dir
        self.port = port
        self.config = config
        self.env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port,
                        ROS_HOSTNAME=os.environ.get('ROS_HOSTNAME', 'localhost'))
        self.env.pop('ROS_IP', None)
        self.master = None
        self.launch = None
        self.follower = LogFollower(os.path.join(out_dir, EVENTS_FILE))
        self._logs = []

    def _log(self, name):
        f = open(os.path.join(self.out_dir, name), 'w')
        self._logs.append(f)
        return f

    def start_master(self):
        log = self._log('rosmaster.log')
        self.master = subprocess.Popen(['rosmaster', '--core', '-p', str(self.port)],
                                       stdout=log, stderr=subprocess.STDOUT, env=self.env,
                                       start_new_session=True)
        import rosgraph
        master = rosgraph.Master('/run_mission', master_uri=self.env['ROS_MASTER_URI'])
        deadline = time.monotonic() + self.config['startup']['master_timeout']
        while time.monotonic() < deadline:
            if self.master.poll() is not None:
                raise RuntimeError('rosmaster exited (see %s/rosmaster.log)' % self.out_dir)
            try:
                master.getPid()
                # roslaunch takes its run id (log folder) from the master that roscore would
                # have set; a bare rosmaster has none.
                master.setParam('/run_id', str(uuid.uuid1()))
                return
            except Exception:
                time.sleep(0.2)
        raise RuntimeError('rosmaster did not answer on port %d' % self.port)

    def start_launch(self, launch_file, launch_args):
        # roslaunch through its Python API in a child of its own (launch_supervisor.py)
        cmd = [sys.executable, '-m', 'andabata_bringup.launch_supervisor',
               os.path.join(self.out_dir, EVENTS_FILE), launch_file] + launch_args
        with open(os.path.join(self.out_dir, 'roslaunch.cmd'), 'w') as f:
            f.write(' '.join(cmd) + '\n')
        log = self._log('roslaunch.log')
        env = dict(self.env, ROS_LOG_DIR=os.path.join(self.out_dir, 'ros_log'),
                   PYTHONUNBUFFERED='1')
        self.launch = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                       start_new_session=True)

    def launch_exited(self):
        return self.launch is not None and self.launch.poll() is not None

    def stop(self):
        """Stops roslaunch (which stops its nodes), then any node left over, then the master."""
        cfg = self.config['shutdown']
        if self.launch is not None and self.launch.poll() is None:
            stop_pid(self.launch.pid, signal.SIGINT, cfg['roslaunch_sigint_timeout'])
        if self.launch is not None:
            try:
                self.launch.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
        for pid in self.follower.poll().pids():
            stop_pid(pid, signal.SIGINT, cfg['process_kill_timeout'])
        if self.master is not None and self.master.poll() is None:
            stop_pid(self.master.pid, signal.SIGINT, cfg['process_kill_timeout'])
            try:
                self.master.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
        for f in self._logs:
            f.close()

    def leftovers(self):
        pids = list(self.follower.poll().pids())
        pids += [p.pid for p in (self.master, self.launch) if p is not None]
        return [pid for pid in pids if alive(pid)]


def wait_for_publishers(published, topics, timeout, period=0.2, clock=time.monotonic,
                        sleep=time.sleep):
    """Waits until every name in topics has a publisher; returns those still without one
    after timeout [s] (empty: all there). published() -> names of the published topics."""
    wanted = set(topics)
    deadline = clock() + timeout
    while True:
        wanted -= set(published())
        if not wanted or clock() > deadline:
            return sorted(wanted)
        sleep(period)
