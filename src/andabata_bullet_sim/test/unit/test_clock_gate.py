"""The synchronous clock gate on its own: when it holds, what releases it, the re-arm rule."""
import collections
import threading

from andabata_bullet_sim.clock_gate import ClockGate

Scan = collections.namedtuple('Scan', 'stamp half_turn completes_half_turn')
PERIOD = 0.025


def gate(timeout=0.05):
    return ClockGate(run_on=0.1, max_lag=0.1, timeout=timeout, scan_period=PERIOD)


def never():
    return False


def finish_half_turn(g, first=1.0, last=4.275, turn=0):
    """Scans of one half turn; returns map_due at its last scan's time."""
    g.map_due(Scan(first, turn, False), first + PERIOD)
    return g.map_due(Scan(last, turn, True), last + PERIOD)


def test_no_hold_before_the_first_map():
    g = gate()
    assert finish_half_turn(g) is None
    assert g.until() == 4.275 + PERIOD + 0.1
    assert g.map_due(None, g.until()) is None
    assert g.until() is None  # released: nothing would answer


def test_holds_after_the_run_on_until_map_zero_of_that_half_turn():
    g = gate(timeout=30.0)
    g.on_map(0, 0.5)  # the stack is up
    assert finish_half_turn(g) is None
    end = g.until()
    assert end == 4.275 + PERIOD + 0.1
    assert g.map_due(None, end - 0.01) is None  # still running on
    assert g.map_due(None, end) == 1.0
    g.on_map(1, 1.0)  # a later map of the scan does not release it
    threading.Timer(0.05, g.on_map, (0, 1.0)).start()
    assert g.wait_for_map(1.0, never)
    assert (g.map_holds.holds, g.map_holds.timeouts) == (1, 0)
    assert g.until() is None


def test_map_hold_times_out_and_counts_it():
    g = gate()
    g.on_map(0, 0.5)
    finish_half_turn(g)
    start = g.map_due(None, g.until())
    assert not g.wait_for_map(start, never)
    assert (g.map_holds.holds, g.map_holds.timeouts) == (1, 1)
    assert g.map_holds.held > 0.0


def test_stop_ends_a_hold():
    g = gate(timeout=30.0)
    g.on_map(0, 0.5)
    finish_half_turn(g)
    assert g.wait_for_map(g.map_due(None, g.until()), lambda: True)
    assert g.map_holds.timeouts == 0


def test_late_node_holds_until_it_answers():
    g = gate(timeout=30.0)
    g.answer('odom', 1.0, now=1.0)
    g.answer('cmd_vel', 1.0, now=1.0)
    assert g.late(1.05) == []
    assert g.late(1.2) == ['odom', 'cmd_vel']
    threading.Timer(0.05, g.answer, ('odom', 1.15, 1.2)).start()
    threading.Timer(0.05, g.answer, ('cmd_vel', 1.2, 1.2)).start()
    assert g.wait_for_late(1.2, never) == []
    assert g.late(1.2) == []


def test_given_up_node_is_waited_for_again_only_once_it_keeps_up():
    g = gate()
    g.answer('odom', 1.0, now=1.0)
    assert g.late(2.0) == ['odom']
    assert g.wait_for_late(2.0, never) == ['odom']   # silent for the timeout: given up
    assert g.lag_holds.timeouts == 1
    assert g.late(5.0) == []
    g.answer('odom', 1.5, now=2.0)  # still lagging: not waited for
    assert g.answered['odom'] is None and g.late(5.0) == []
    g.answer('odom', 1.95, now=2.0)  # keeps up again
    assert g.answered['odom'] == 1.95
    assert g.late(2.0) == [] and g.late(2.1) == ['odom']


def test_answers_never_go_back_in_time():
    g = gate()
    g.answer('cmd_vel', 3.0, now=3.0)
    g.answer('cmd_vel', 2.95, now=3.0)
    assert g.answered['cmd_vel'] == 3.0


def test_hold_after_step_holds_for_the_map_then_for_late_nodes_and_warns_of_timeouts():
    g = gate()
    events = []
    g.on_map(0, 0.5)
    g.answer('odom', 4.3, now=4.3)
    finish_half_turn(g)
    end = g.until()

    def step(now):
        return g.hold_after_step(None, now, lambda: events.append('hold'), never, events.append)
    assert not step(end - 0.01) and events == []        # running on, nobody late
    assert step(end)                                    # no map (nor odom) within the timeout
    assert events[0] == 'hold' and events[1].startswith('no map of the 3D scan of 1.000 s')
    assert events[2] == 'hold' and events[3].startswith('no odom after sim time')
    assert (g.map_holds.timeouts, g.lag_holds.timeouts) == (1, 1)
    events.clear()
    assert not step(end + 0.1) and events == []         # odom given up on: no hold


def test_summary_counts_both_kinds_of_hold():
    g = gate()
    g.map_holds.holds, g.map_holds.held, g.map_holds.timeouts = 4, 2.0, 1
    g.lag_holds.holds = 3
    maps, lag = g.summary(12.34)
    assert maps == ('synchronous: 4 holds, 2.0 s wall held in all (500 ms each), 1 timeouts, '
                    'at sim time 12.3 s')
    assert lag == 'synchronous: 3 holds for late odom or cmd_vel, 0.0 s wall held in all, 0 timeouts'
