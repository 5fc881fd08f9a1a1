import copy
import dataclasses

import numpy as np
import pytest

import synthetic
from andabata_bringup.playback_compare import compare, label_agreement


# The synthetic live log: scans every 3.3 s from t = 0 to 33 s, the clock stops at 40 s. Its
# first scan is never compared (mapped before the synchronous hold was armed): 10 scans.
BAG = (-1.0, 40.0)  # [s] first and last 2D scan of the recording


def nth(log, k):
    return sorted(s['stamp'] for s in log.scans)[k]


def drop_scan(log, stamp):
    log.scans = [s for s in log.scans if s['stamp'] != stamp]
    log.maps = [m for m in log.maps if m.scan_stamp != stamp]
    log.clouds.pop(stamp, None)


def add_scan(log, stamp, like):
    log.scans.append({'stamp': stamp, 'points': 1000})
    log.clouds[stamp] = log.clouds[like]
    for m in [m for m in log.maps if m.scan_stamp == like]:
        log.maps.append(dataclasses.replace(m, scan_stamp=stamp))


def test_identical_runs_agree_fully():
    live = synthetic.straight_log(length=20.0)
    result = compare(live, copy.deepcopy(live), *BAG)
    assert result['scans_live'] == result['scans_playback'] == result['scans_matched'] == 10
    assert result['maps_live'] == result['maps_playback'] == 3 * result['scans_live']
    assert result['label_agreement'] == 1.0


def test_changed_labels_and_missing_maps_show():
    live = synthetic.straight_log(length=20.0)
    play = copy.deepcopy(live)
    first = nth(play, 1)
    cloud = play.clouds[first]
    cloud[:100, 3] = np.where(cloud[:100, 3] == 1, 2, 1)
    play.maps = [m for m in play.maps if not (m.scan_stamp == first and m.map_index == 2)]
    result = compare(live, play, *BAG)
    n = result['points_compared']
    assert result['label_agreement'] == pytest.approx(1 - 100 / n)
    assert result['maps_playback'] == result['maps_live'] - 1


def test_lost_or_invented_scans_show():
    live = synthetic.straight_log(length=20.0)
    lost = copy.deepcopy(live)
    drop_scan(lost, nth(live, 3))
    result = compare(live, lost, *BAG)
    assert result['scans_playback'] == result['scans_live'] - 1
    assert result['maps_playback'] == result['maps_live'] - 3
    invented = copy.deepcopy(live)
    add_scan(invented, 11.0, like=nth(live, 3))
    result = compare(live, invented, *BAG)
    assert result['scans_playback'] == result['scans_live'] + 1
    assert result['scans_matched'] == result['scans_live']


def test_a_scan_before_the_live_stack_woke_up_is_not_compared():
    # Debian 13: the recording began before the live assembler's first whole half turn, so
    # the playback has one scan more at the start.
    live = synthetic.straight_log(length=20.0)
    play = copy.deepcopy(live)
    add_scan(play, -3.3, like=0.0)
    result = compare(live, play, -4.0, BAG[1])
    assert result['scans_live'] == result['scans_playback'] == result['scans_matched'] == 10


def test_a_scan_at_the_very_start_of_the_bag_is_not_compared():
    # The playback's assembler discards the half turn it wakes up in, even a whole one.
    live = synthetic.straight_log(length=20.0)
    drop_scan(live, 0.0)  # (the live stack's first scan came earlier)
    live.scans.append({'stamp': -3.3, 'points': 1000})
    play = copy.deepcopy(live)
    drop_scan(play, nth(live, 1))
    result = compare(live, play, nth(live, 1), BAG[1])
    assert result['window'][0] > nth(live, 1)
    assert result['scans_live'] == result['scans_playback'] == result['scans_matched'] == 9


def test_the_live_stacks_first_scan_is_not_compared():
    # Mapped before the synchronous hold was armed, it may have fewer maps than on playback.
    live = synthetic.straight_log(length=20.0)
    live.maps = [m for m in live.maps if not (m.scan_stamp == 0.0 and m.map_index == 2)]
    result = compare(live, copy.deepcopy(synthetic.straight_log(length=20.0)), *BAG)
    assert result['maps_live'] == result['maps_playback'] == 30


def test_scans_near_the_end_are_not_compared():
    live = synthetic.straight_log(length=20.0)
    live.t_end = 38.0  # the live run stopped 5 s after the last scan began
    play = copy.deepcopy(live)
    drop_scan(play, nth(live, -1))
    result = compare(live, play, *BAG)
    assert result['scans_live'] == result['scans_playback'] == result['scans_matched'] == 9
    # ... nor after the end of the recording, even if the live run went on
    live.t_end = 60.0
    result = compare(live, play, BAG[0], 38.0)
    assert result['scans_live'] == result['scans_playback'] == 9


def test_clouds_of_other_sizes_are_matched_by_position():
    rng = np.random.default_rng(0)
    a = np.column_stack([rng.uniform(0, 10, (500, 3)), rng.integers(1, 4, 500)])
    b = a[rng.permutation(500)]
    assert label_agreement(a, b[:499]) == (pytest.approx(499 / 500), 500)
    assert label_agreement(a, b[:250])[0] == pytest.approx(0.5)
    moved = b[:499].copy()
    moved[:, :3] += 0.02  # 2 cm of odometry error
    assert label_agreement(a, moved) == (pytest.approx(499 / 500), 500)
    moved[:, :3] += 0.5
    assert label_agreement(a, moved)[0] < 0.1
    assert np.isnan(label_agreement(a, None)[0])


def test_clouds_of_the_same_beams_are_matched_by_index_even_when_moved():
    rng = np.random.default_rng(0)
    a = np.column_stack([rng.uniform(0, 10, (500, 3)), rng.integers(1, 4, 500)])
    b = a.copy()
    b[:, :3] += 0.2  # the playback's odometry 20 cm off
    b[:50, 3] = np.where(a[:50, 3] == 1, 2, 1)
    assert label_agreement(a, b) == (pytest.approx(0.9), 500)
