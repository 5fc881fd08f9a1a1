"""run_mission's progress bar: sim time, distance, waypoint i/N and the distance to it, rtf."""
import sys


def progress_text(monitor, rtf, state, total):
    """One status line of a MissionMonitor; total = the sim-time limit [s]."""
    n = len(monitor.waypoints)
    wp = min(monitor.waypoint_index + 1, n)
    return ('%s %.0f/%.0f s sim | %.1f m | waypoint %d/%d at %.1f m | rtf %.1fx'
            % (state, monitor.elapsed, total, monitor.distance, wp, n,
               monitor.distance_to_waypoint(), rtf))


class RtfMeter:
    """Real-time factor [-] over windows of at least `window` wall seconds."""

    def __init__(self, window=2.0):
        self.window = window
        self.rtf = 0.0
        self._last = None  # (sim, wall) at the start of the window

    def update(self, sim, wall):
        if sim is None:
            return self.rtf
        if self._last is None:
            self._last = (sim, wall)
        elif wall - self._last[1] >= self.window:
            self.rtf = (sim - self._last[0]) / (wall - self._last[1])
            self._last = (sim, wall)
        return self.rtf


class Progress:
    """tqdm bar over the sim-time limit with distance, waypoint and rtf (or plain lines)."""

    def __init__(self, total, enabled):
        self.bar = None
        self.total = max(1, round(total))
        if enabled:
            from tqdm import tqdm
            self.bar = tqdm(total=self.total, dynamic_ncols=True, leave=True,
                            bar_format='{l_bar}{bar:24}{r_bar}')

    def update(self, monitor, rtf, state):
        if self.bar is None:
            return
        self.bar.n = min(round(monitor.elapsed), self.bar.total)
        text = progress_text(monitor, rtf, state, self.bar.total)
        head, tail = text.split(' ', 1)
        self.bar.bar_format = head + ' {bar:24} ' + tail.replace('{', '{{').replace('}', '}}')
        self.bar.refresh()

    def write(self, text):
        if self.bar is not None:
            self.bar.write(text, file=sys.stderr)
        else:
            print(text, file=sys.stderr, flush=True)

    def close(self):
        if self.bar is not None:
            self.bar.close()
