"""Pacing, the start-up wait and the diagnostics' figures, on a fake wall clock."""
import pytest

from andabata_bullet_sim.clock_gate import ClockGate
from andabata_bullet_sim.wall_time import Pacer, RateMeter, SimulatorStatus, wait_for_topics


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t

    def sleep(self, dt):
        self.t += dt


def test_pacer_holds_sim_time_at_the_real_time_factor():
    clock = Clock()
    p = Pacer(2.0, clock)
    p.restart(10.0)
    assert p.delay(10.0) == 0.0
    assert p.delay(11.0) == pytest.approx(0.5)     # 1 s of sim time = 0.5 s of wall time at 2x
    clock.sleep(0.7)
    assert p.delay(11.0) == 0.0                    # late: step on at once
    assert p.delay(12.0) == pytest.approx(0.3)


def test_pacer_far_behind_does_not_catch_up_later():
    clock = Clock()
    p = Pacer(1.0, clock)
    p.restart(0.0)
    clock.sleep(5.0)
    assert p.delay(1.0) == 0.0                     # 4 s behind: starts pacing afresh here
    assert p.delay(1.5) == pytest.approx(0.5)


def test_pacer_as_fast_as_possible():
    clock = Clock()
    p = Pacer(0.0, clock)
    assert p.delay(1e6) == 0.0


def test_wait_for_topics_until_all_are_published():
    clock = Clock()
    seen = [[], ['/a'], ['/a', '/b', '/c']]
    missing = wait_for_topics(['/a', '/b'], lambda: seen.pop(0), 10.0, lambda: False,
                              pytest.fail, clock=clock, sleep=clock.sleep)
    assert missing == set() and seen == [] and clock.t == pytest.approx(100.4)


def test_wait_for_topics_gives_up_names_the_missing_and_survives_a_failing_master():
    clock = Clock()
    errors = []

    def published():
        if not errors:
            errors.append('once')
            raise OSError('master gone')
        return ['/a']
    warned = []
    missing = wait_for_topics(['/a', '/b'], published, 1.0, lambda: False, warned.append,
                              period=0.25, clock=clock, sleep=clock.sleep)
    assert missing == {'/b'} and clock.t == 101.25    # the first poll past the timeout
    assert [str(e) for e in warned] == ['master gone']
    assert wait_for_topics(['/b'], lambda: [], 10.0, lambda: True, warned.append,
                           clock=clock, sleep=clock.sleep) == {'/b'}
    assert wait_for_topics([], pytest.fail, 10.0, lambda: False, pytest.fail) == set()


def test_rate_meter_since_the_last_report():
    m = RateMeter(10.0, 0.0)
    assert m.report(12.0, 8.0, 0) == (pytest.approx(4.0), False)
    assert m.report(13.0, 8.5, 2) == (pytest.approx(0.5), True)
    assert m.report(14.0, 9.5, 2) == (pytest.approx(1.0), False)


def test_simulator_status_running_paused_and_a_gate_that_timed_out():
    status = SimulatorStatus(10.0, 0.0, 0.0)
    assert status.report(12.0, 8.0, paused=False) == (False, 'running', [
        ('rtf', '4.00'), ('rtf wanted', 'as fast as possible'), ('sim time [s]', '8.0')])
    assert status.report(13.0, 8.0, paused=True)[:2] == (False, 'paused')
    gate = ClockGate(run_on=0.1, max_lag=0.1, timeout=1.0, scan_period=0.025)
    status = SimulatorStatus(10.0, 0.0, 2.0, gate)
    assert status.report(11.0, 2.0, paused=False)[1:] == ('running', [
        ('rtf', '2.00'), ('rtf wanted', '2'), ('sim time [s]', '2.0'), ('sync: holds', 0),
        ('sync: wall time held [s]', '0.0'), ('sync: timeouts', 0)])
    gate.map_holds.holds, gate.map_holds.held, gate.map_holds.timeouts = 3, 1.5, 1
    gate.lag_holds.holds, gate.lag_holds.held = 2, 0.25
    warn, text, values = status.report(12.0, 3.0, paused=True)
    assert (warn, text) == (True, 'sync gate timed out (stack too slow)')
    assert values[3:] == [('sync: holds', 5), ('sync: wall time held [s]', '1.8'),
                          ('sync: timeouts', 1)]
    assert status.report(13.0, 4.0, paused=False)[:2] == (False, 'running')  # none since
