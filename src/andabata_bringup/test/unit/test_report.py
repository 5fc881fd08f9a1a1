import json
import os

import numpy as np
import pytest

import synthetic
from andabata_bringup import report
from andabata_bringup.mission_log import MissionLog

EXPECTED = ('metrics.json', 'trajectory.png', 'trajectory_time.png', 'elevation_heading.png',
            'classified_scan.png', 'polar_maps.png', 'report.html')
KEYS = ('success', 'reason', 'waypoints_reached', 'path_length_m', 'duration_s', 'scans',
        'points_per_scan_mean', 'maps', 'collisions', 'ditch_time_s', 'min_clearance_m',
        'latency_ms', 'rtf')


def test_report_writes_every_file_with_the_required_keys(tmp_path):
    log = synthetic.straight_log()
    report.write_report(str(tmp_path), log, synthetic.world())
    for name in EXPECTED:
        path = tmp_path / name
        assert path.is_file() and path.stat().st_size > 0, name
    with open(tmp_path / 'metrics.json') as f:
        m = json.load(f)
    for key in KEYS:
        assert key in m, key
    html = (tmp_path / 'report.html').read_text()
    for paper_number in ('161', '186', '558', '32,000'):
        assert paper_number in html
    for name in EXPECTED[1:6]:
        assert 'src="%s"' % name in html


def test_png_has_content(tmp_path):
    import matplotlib.image as mpimg
    report.write_report(str(tmp_path), synthetic.straight_log(), synthetic.world())
    img = mpimg.imread(str(tmp_path / 'polar_maps.png'))
    # Green, red and white cells are all drawn.
    rgb = img[..., :3].reshape(-1, 3)
    assert np.any((rgb[:, 1] > 0.5) & (rgb[:, 0] < 0.3))
    assert np.any((rgb[:, 0] > 0.7) & (rgb[:, 1] < 0.3))


def test_pick_scan_prefers_the_scan_near_the_ditch():
    log = synthetic.straight_log(length=20.0, speed=0.5)
    stamp, maps = report.pick_scan(log, synthetic.world())
    assert len(maps) == 3 and [m.map_index for m in maps] == [0, 1, 2]
    # The ditch is at x=20: the last scan with a cloud is the closest.
    assert stamp == max(log.clouds)


def test_log_round_trip_and_redraw(tmp_path):
    log = synthetic.straight_log()
    log.collisions = [(3.0, 'rock')]
    log.save(str(tmp_path / 'mission_log.npz'))
    back = MissionLog.load(str(tmp_path / 'mission_log.npz'))
    assert np.array_equal(back.truth, log.truth)
    assert back.collisions == [(3.0, 'rock')]
    assert len(back.maps) == len(log.maps)
    assert np.array_equal(back.maps[4].labels, log.maps[4].labels)
    assert back.maps[4].scan_stamp == pytest.approx(log.maps[4].scan_stamp)
    assert set(back.clouds) == set(log.clouds)
    assert back.arrivals == log.arrivals
    assert report.main([str(tmp_path)]) == 0
    assert (tmp_path / 'report.html').is_file()


def test_report_of_a_failed_mission_without_maps(tmp_path):
    log = MissionLog(truth=np.array([[0, 0, 0, 0, 0, 0, 0], [1, 0.1, 0, 0, 0, 0, 0.2]]),
                     waypoints=np.array([[10.0, 0.0]]))
    log.reason = 'interrupted by the user'
    m = report.write_report(str(tmp_path), log, synthetic.world())
    assert m['success'] is False and m['maps'] == 0
    assert 'interrupted' in (tmp_path / 'report.html').read_text()


def test_main_without_log_says_so(tmp_path, capsys):
    assert report.main([str(tmp_path)]) == 2
    assert 'mission_log.npz' in capsys.readouterr().err


def test_time_stamps_are_round_and_not_too_many():
    from andabata_bringup.figures import time_step
    assert time_step(45.0) == 5.0
    assert time_step(600.0) == 60.0
    assert time_step(100000.0) == 1200.0
