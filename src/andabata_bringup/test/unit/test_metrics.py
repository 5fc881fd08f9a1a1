import numpy as np
import pytest

import synthetic
from andabata_bringup import metrics
from andabata_bringup.world_view import WorldView


def test_straight_mission_metrics():
    log = synthetic.straight_log(length=20.0, speed=0.5)
    m = metrics.compute_metrics(log, synthetic.world())
    assert m['success'] is True and m['reason'] == 'all_reached'
    assert m['path_length_m'] == pytest.approx(20.0, abs=0.02)
    # The straight line ends on the last waypoint's proximity circle (3 m).
    assert m['straight_line_m'] == pytest.approx(17.0, abs=0.01)
    assert m['path_length_ratio'] == pytest.approx(20.0 / 17.0, abs=0.01)
    assert m['duration_s'] == pytest.approx(40.0)
    assert m['rtf'] == pytest.approx(4.0)
    assert m['scans'] == len(log.scans) and m['maps'] == 3 * len(log.scans)
    assert m['points_per_scan_mean'] == pytest.approx(1200)
    assert m['collisions'] == 0
    assert m['ditch_time_s'] == 0.0
    # The rock (radius 0.5, conservative polygon) at (10, 1) is about 0.5 - 0.27 m from the side.
    assert m['min_clearance_class'] == 'rock'
    assert 0.15 < m['min_clearance_m'] < 0.25
    assert m['climb_m'] == pytest.approx(2.0, abs=0.06)
    lat = m['latency_ms']
    assert lat['features']['median'] == pytest.approx(20.0, abs=1e-6)
    assert lat['classifier']['p95'] == pytest.approx(30.0, abs=1e-6)
    assert lat['map']['median'] == pytest.approx(10.0, abs=1e-6)
    assert lat['perception_to_map']['n'] == len(log.scans)


def test_ditch_time_counts_time_over_the_ditch():
    # The ditch spans x 19..21, y 2..8; driving along y=5 crosses 2 m of it at 0.5 m/s.
    log = synthetic.straight_log(length=30.0, speed=0.5, y=5.0)
    assert metrics.ditch_time(log.truth, synthetic.world()) == pytest.approx(4.0, abs=0.05)
    m = metrics.compute_metrics(log, synthetic.world())
    assert m['min_clearance_m'] == 0.0


def test_collision_events_merge_contact_bursts():
    contacts = [(1.0, 'rock'), (1.1, 'rock'), (1.5, 'rock'), (10.0, 'tree'), (30.0, 'fence')]
    assert metrics.collision_events(contacts) == 3
    assert metrics.collision_events([]) == 0


def test_latency_ignores_scans_missing_downstream():
    arrivals = {'points/levelled': {1.0: 10.0, 2.0: 20.0},
                'points/features': {1.0: 10.5}}
    lat = metrics.stage_latencies(arrivals)
    assert lat['features'] == {'median': 500.0, 'p95': 500.0, 'n': 1}
    assert 'classifier' not in lat


def test_empty_log_gives_zeros_not_errors():
    from andabata_bringup.mission_log import MissionLog
    m = metrics.compute_metrics(MissionLog(), WorldView(extent=(0, 1, 0, 1)))
    assert m['path_length_m'] == 0.0 and m['scans'] == 0 and m['success'] is False
    assert np.isnan(m['min_clearance_m'])
    safe = metrics.json_safe(m)
    assert safe['min_clearance_m'] is None


def test_mission_window_cuts_before_start_and_after_end():
    log = synthetic.straight_log(length=10.0, speed=0.5)
    log.t_start, log.t_end = 5.0, 15.0
    m = metrics.compute_metrics(log, synthetic.world())
    assert m['path_length_m'] == pytest.approx(5.0, abs=0.02)
    assert m['duration_s'] == pytest.approx(10.0)
