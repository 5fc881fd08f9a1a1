"""Synchronous mode's clock gate: scan and answer stamps in, hold or release out (no ROS).

After each half turn of the scanner (a 3D scan) the clock runs on `run_on`, then holds until
the stack's first map of that 3D scan; between those holds it never runs more than `max_lag`
past the newest answer of each 50 Hz node (odom stamps, the sim time cmd_vel arrived at), so
that their sim-time watchdogs do not trip because the machine is slower than the clock. Every
hold ends after `timeout` of wall time at the latest. Answers and maps arrive on other threads
(subscriber callbacks): they go through one condition variable.
"""
import threading
import time


class HoldStats:
    """How often and how long (wall time [s]) the clock was held, and how often in vain."""

    def __init__(self):
        self.holds, self.held, self.timeouts = 0, 0.0, 0


class ClockGate:

    def __init__(self, run_on, max_lag, timeout, scan_period, answering=('odom', 'cmd_vel')):
        self.run_on, self.max_lag, self.timeout = run_on, max_lag, timeout
        self.scan_period = scan_period
        self.cond = threading.Condition()
        self.mapped = None       # newest scan stamp [s] with a first map; None: no map yet
        self._turn = None        # (half-turn index, stamp of its first 2D scan [s])
        self._hold_at = None     # (scan stamp to wait for, sim time to hold at) [s]
        # Newest sim time [s] each node answered at; None: not heard (again) yet.
        self.answered = dict.fromkeys(answering)
        self.map_holds, self.lag_holds = HoldStats(), HoldStats()

    # --- inputs (any thread) --------------------------------------------------------------
    def on_map(self, map_index, scan_stamp):
        """A traversability map; only map 0 of a 3D scan releases the hold for it."""
        if map_index == 0:
            with self.cond:
                self.mapped = max(self.mapped or 0.0, scan_stamp)
                self.cond.notify()

    def answer(self, name, t, now):
        """Node `name` answered for sim time t while the clock was at `now`."""
        with self.cond:
            if self.answered[name] is None and t < now - self.max_lag:
                # Given up on (or not yet heard): waited for again only once it keeps up, so that
                # a node that lags behind (odometry without encoders) is not held for each step.
                return
            self.answered[name] = max(self.answered[name] or 0.0, t)
            self.cond.notify()

    # --- decisions (the stepping thread) --------------------------------------------------
    def until(self):
        """Sim time [s] the simulator may step (and read ahead) to; None: no limit."""
        return self._hold_at[1] if self._hold_at else None

    def map_due(self, scan, now):
        """After a step that read `scan` (or None) at sim time now: the stamp of the half turn
        whose first map the clock must wait for now, else None.

        The run-on past the half turn lets the scan assembler see the first 2D scan of the next
        half turn and its TF, which it needs to close the 3D scan. No hold before the stack's
        first map: before it nothing answers (the assembler discards the half turn it wakes
        up in).
        """
        if scan is not None:
            if self._turn is None or scan.half_turn != self._turn[0]:
                self._turn = (scan.half_turn, scan.stamp)
            if scan.completes_half_turn:
                end = scan.stamp + self.scan_period
                self._hold_at = (self._turn[1], end + self.run_on)
        if self._hold_at is None or now < self._hold_at[1] - 1e-9:
            return None
        start = self._hold_at[0]
        self._hold_at = None
        return None if self.mapped is None else start

    def wait_for_map(self, start, stop):
        """Holds until a map of the half turn from `start` (the assembler may see it begin one
        2D scan later than the simulator); False when it timed out."""
        return self._hold(lambda: self.mapped >= start - 1e-4, self.map_holds, stop)

    def late(self, now):
        """Names of the nodes (heard from) whose newest answer is more than max_lag behind."""
        now = now - self.max_lag + 1e-9
        return [n for n, t in self.answered.items() if t is not None and t < now]

    def wait_for_late(self, now, stop):
        """Holds until no node is late at sim time now; the nodes still late after `timeout`
        are given up on (returned) until they answer in time again."""
        if not self._hold(lambda: not self.late(now), self.lag_holds, stop):
            with self.cond:
                late = self.late(now)
                for n in late:
                    self.answered[n] = None
            return late  # (empty if one answered just now)
        return []

    def hold_after_step(self, scan, now, on_hold, stop, warn):
        """After each step (that read `scan` or None, clock at sim time now): holds for the
        first map of a finished 3D scan, then for late nodes. on_hold() is called as a hold
        begins (the stack must see the time it is held at), warn(text) when one timed out.
        True when it held the clock."""
        held = False
        start = self.map_due(scan, now)
        if start is not None:
            on_hold()
            if not self.wait_for_map(start, stop):
                warn('no map of the 3D scan of %.3f s within %.1f s (wall); running on'
                     % (start, self.timeout))
            held = True
        if self.late(now):
            on_hold()
            late = self.wait_for_late(now, stop)
            if late:
                warn('no %s after sim time %.3f s within %.1f s (wall); running on without '
                     'waiting for it' % (' or '.join(late), now - self.max_lag, self.timeout))
            held = True
        return held

    def _hold(self, done, stats, stop):
        """Waits until done() (checked under the lock), stop() or `timeout` of wall time;
        counts into stats. False when it timed out."""
        wall = time.monotonic()
        deadline = wall + self.timeout
        ok = True
        with self.cond:
            while not done() and not stop():
                left = deadline - time.monotonic()
                if left <= 0:
                    stats.timeouts += 1
                    ok = False
                    break
                self.cond.wait(min(left, 0.1))
        stats.holds += 1
        stats.held += time.monotonic() - wall
        return ok

    def summary(self, now):
        """Two lines for the log at sim time now: the holds for maps, and those for late odom
        or cmd_vel."""
        h, lag = self.map_holds, self.lag_holds
        return ('synchronous: %d holds, %.1f s wall held in all (%.0f ms each), %d timeouts, at '
                'sim time %.1f s' % (h.holds, h.held, 1000.0 * h.held / max(h.holds, 1),
                                     h.timeouts, now),
                'synchronous: %d holds for late odom or cmd_vel, %.1f s wall held in all, '
                '%d timeouts' % (lag.holds, lag.held, lag.timeouts))
