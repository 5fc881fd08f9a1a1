"""Reads roslaunch's console output: which processes started (with their pid) and which died.

run_mission runs roslaunch as a child process with its output in DIR/roslaunch.log; roslaunch
itself only prints when a node dies, so the log is the reliable place to learn which one.
"""
import re

STARTED = re.compile(r'process\[([^\[\]]+)\]: started with pid \[(\d+)\]')
DIED = re.compile(r'\[([^\[\]]+)\] process has died (?:\[pid (\d+), exit code (-?\d+)|without)')
REQUIRED_DIED = re.compile(r'REQUIRED process \[([^\[\]]+)\] has died')
# After a REQUIRED line roslaunch prints the exit description without the process name.
EXIT_CODE = re.compile(r'process has died (?:\[pid \d+, exit code (-?\d+)|without)')
FINISHED = re.compile(r'\[([^\[\]]+)\] process has finished cleanly')
# A respawn="true" process: roslaunch prints its death as above, then this after respawn_delay.
RESTARTED = re.compile(r'\[([^\[\]]+)\] restarting process')


def node_name(process):
    """roslaunch process name 'classifier-3' -> node name 'classifier'."""
    return re.sub(r'-\d+$', '', process)


class LaunchLog:
    """Incremental parser: feed() new text, read started/died/finished."""

    def __init__(self):
        self.started = {}    # process name -> pid
        self.died = []       # (node name, exit code) in order
        self.finished = []   # node names that exited with code 0
        self.restarted = []  # node names respawned by roslaunch, in order
        self._tail = ''
        self._required = None  # name of a required process whose exit description follows

    def feed(self, text):
        lines = (self._tail + text).split('\n')
        self._tail = lines.pop()
        for line in lines:
            if self._required is not None:
                name, self._required = self._required, None
                if 'process has finished cleanly' in line:
                    self.finished.append(name)
                    continue
                m = EXIT_CODE.search(line)
                if m:
                    self.died.append((name, int(m.group(1)) if m.group(1) else None))
                    continue
                self.died.append((name, None))
            m = REQUIRED_DIED.search(line)
            if m:
                self._required = node_name(m.group(1))
                continue
            m = STARTED.search(line)
            if m:
                self.started[m.group(1)] = int(m.group(2))
                continue
            m = DIED.search(line)
            if m:
                code = m.group(3)
                self.died.append((node_name(m.group(1)), None if code is None else int(code)))
                continue
            m = FINISHED.search(line)
            if m:
                self.finished.append(node_name(m.group(1)))
                continue
            m = RESTARTED.search(line)
            if m:
                self.restarted.append(node_name(m.group(1)))

    def pids(self):
        return sorted(self.started.values())


class LogFollower:
    """Follows a growing file, feeding new text to a LaunchLog."""

    def __init__(self, path, parser=None):
        self.path = path
        self.parser = parser or LaunchLog()
        self._offset = 0

    def poll(self):
        try:
            with open(self.path, 'r', errors='replace') as f:
                f.seek(self._offset)
                text = f.read()
                self._offset = f.tell()
        except FileNotFoundError:
            return self.parser
        if text:
            self.parser.feed(text)
        return self.parser
