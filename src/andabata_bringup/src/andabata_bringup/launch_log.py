"""Reads launch_supervisor's event lines: which processes started (with their pid) and which died.

run_mission runs roslaunch through launch_supervisor.py as a child process; it writes one line
per event to DIR/launch_events.log (roslaunch's console output stays in DIR/roslaunch.log).
"""
import re

EVENTS_FILE = 'launch_events.log'


def node_name(process):
    """roslaunch process name 'classifier-3' -> node name 'classifier'."""
    return re.sub(r'-\d+$', '', process)


class LaunchLog:
    """Incremental reader: feed() new text, read started/died/finished/restarted."""

    def __init__(self):
        self.started = {}    # process name -> pid
        self.died = []       # (node name, exit code or None) in order
        self.final = []      # node names that died without respawn="true", in order
        self.finished = []   # node names that exited with code 0
        self.restarted = []  # node names respawned by roslaunch, in order
        self._tail = ''

    def feed(self, text):
        lines = (self._tail + text).split('\n')
        self._tail = lines.pop()
        for line in lines:
            words = line.split()
            if len(words) == 3 and words[0] == 'started':
                self.started[words[1]] = int(words[2])
            elif len(words) == 4 and words[0] == 'died':
                code = words[2]
                self.died.append((node_name(words[1]),
                                  None if code == 'None' else int(code)))
                if words[3] == 'final':
                    self.final.append(node_name(words[1]))
            elif len(words) == 2 and words[0] == 'finished':
                self.finished.append(node_name(words[1]))
            elif len(words) == 2 and words[0] == 'restarted':
                self.restarted.append(node_name(words[1]))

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
