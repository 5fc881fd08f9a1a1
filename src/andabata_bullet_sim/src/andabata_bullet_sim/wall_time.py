"""The simulator node against wall time (no ROS): pacing to a real-time factor, the start-up
wait for the stack's publishers, and the diagnostics' figures (the real-time factor measured)."""
import time


class Pacer:
    """Keeps sim time at `rtf` times wall time (rtf 0: as fast as possible). A simulator more
    than 1 s of wall time behind does not try to catch up later."""

    def __init__(self, rtf, clock=time.monotonic):
        self.rtf = rtf
        self.clock = clock
        self.restart(0.0)

    def restart(self, sim_time):
        """Pace from here on (after a pause or a hold of the clock)."""
        self.wall0, self.sim0 = self.clock(), sim_time

    def delay(self, sim_time):
        """Wall time [s] to sleep before stepping on from sim_time."""
        if self.rtf <= 0:
            return 0.0
        ahead = self.wall0 + (sim_time - self.sim0) / self.rtf - self.clock()
        if ahead < -1.0:
            self.restart(sim_time)
        return max(ahead, 0.0)


def wait_for_topics(wanted, published, timeout, stopped, warn, period=0.2,
                    clock=time.monotonic, sleep=time.sleep):
    """Polls published() (the names of topics with a publisher) every `period` s until every
    name of `wanted` is among them, stopped() or `timeout` s pass. A failing published() is
    passed to warn(exception) and tried again. Returns the names still missing."""
    wanted = set(wanted)
    deadline = clock() + timeout
    while wanted and not stopped():
        try:
            wanted -= set(published())
        except Exception as e:  # the master is going away: shutdown follows
            warn(e)
        if not wanted or clock() > deadline:
            break
        sleep(period)
    return wanted


class RateMeter:
    """The diagnostics' figures: the real-time factor since the last report and whether the
    synchronous clock gate timed out since (the stack too slow)."""

    def __init__(self, wall, sim_time):
        self.last = (wall, sim_time, 0)

    def report(self, wall, sim_time, timeouts):
        """(real-time factor, timed out since the last report) at wall time and sim time,
        with `timeouts` gate timeouts in all so far."""
        wall0, sim0, timeouts0 = self.last
        self.last = (wall, sim_time, timeouts)
        return (sim_time - sim0) / max(wall - wall0, 1e-9), timeouts > timeouts0


class SimulatorStatus:
    """The diagnostics of the simulator: the real-time factor since the last report, the one
    wanted (rtf_wanted, 0: as fast as possible), sim time and, with the synchronous mode's
    ClockGate (gate; None when not synchronous), its holds."""

    def __init__(self, wall, sim_time, rtf_wanted, gate=None):
        self.rates = RateMeter(wall, sim_time)
        self.rtf_wanted, self.gate = rtf_wanted, gate

    def report(self, wall, sim_time, paused):
        """(warn, summary, [(name, value)]) at wall time and sim time; warn when the gate timed
        out since the last report."""
        holds = [self.gate.map_holds, self.gate.lag_holds] if self.gate else []
        timeouts = sum(h.timeouts for h in holds)
        rate, timed_out = self.rates.report(wall, sim_time, timeouts)
        rtf = self.rtf_wanted
        values = [('rtf', '%.2f' % rate),
                  ('rtf wanted', '%g' % rtf if rtf > 0 else 'as fast as possible'),
                  ('sim time [s]', '%.1f' % sim_time)]
        if self.gate:
            values += [('sync: holds', sum(h.holds for h in holds)),
                       ('sync: wall time held [s]', '%.1f' % sum(h.held for h in holds)),
                       ('sync: timeouts', timeouts)]
        return (timed_out, 'sync gate timed out (stack too slow)' if timed_out else
                'paused' if paused else 'running', values)
