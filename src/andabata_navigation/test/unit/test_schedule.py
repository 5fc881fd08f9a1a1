import pytest

from andabata_navigation.schedule import MapSchedule


def run(schedule, events, t_end, dt=0.01):
    """Steps time; events: {time: scan}. Returns the (time, scan, index) of every map built."""
    built = []
    pending = sorted(events.items())
    for k in range(int(round(t_end / dt)) + 1):
        now = k * dt
        while pending and pending[0][0] <= now + 1e-9:
            schedule.new_scan(pending.pop(0)[1], now)
        due = schedule.due(now)
        if due is not None:
            built.append((round(now, 6), due[0], due[1]))
            schedule.done(now)
    return built


def test_three_maps_per_scan_at_the_right_times(nav_config):
    t_d = nav_config['reactive_navigator']['t_d']
    assert t_d == 0.95
    built = run(MapSchedule(t_d, 3), {1.0: 'a', 4.3: 'b'}, 8.0)
    assert built == [(1.0, 'a', 0), (1.95, 'a', 1), (2.9, 'a', 2),
                     (4.3, 'b', 0), (5.25, 'b', 1), (6.2, 'b', 2)]


def test_newer_scan_replaces_remaining_maps_of_older_one():
    built = run(MapSchedule(0.95, 3), {0.0: 'a', 1.5: 'b'}, 5.0)
    assert built == [(0.0, 'a', 0), (0.95, 'a', 1), (1.5, 'b', 0), (2.45, 'b', 1),
                     (3.4, 'b', 2)]


def test_nothing_due_without_a_scan():
    s = MapSchedule(0.95)
    assert s.due(100.0) is None
    s.done(1.0)
    assert s.due(100.0) is None


def test_bad_parameters():
    with pytest.raises(ValueError, match='t_d'):
        MapSchedule(-1.0)
    with pytest.raises(ValueError, match='maps_per_scan'):
        MapSchedule(1.0, 0)
