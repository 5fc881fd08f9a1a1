import copy

import numpy as np
import pytest

import synthetic
from andabata_bringup.playback_compare import compare, label_agreement


def test_identical_runs_agree_fully():
    live = synthetic.straight_log(length=20.0)
    result = compare(live, copy.deepcopy(live))
    assert result['scans_live'] == result['scans_playback'] == result['scans_matched'] > 0
    assert result['maps_live'] == result['maps_playback'] == 3 * result['scans_live']
    assert result['label_agreement'] == 1.0


def test_changed_labels_and_missing_maps_show():
    live = synthetic.straight_log(length=20.0)
    play = copy.deepcopy(live)
    first = min(play.clouds)
    cloud = play.clouds[first]
    cloud[:100, 3] = np.where(cloud[:100, 3] == 1, 2, 1)
    play.maps = [m for m in play.maps if not (m.scan_stamp == first and m.map_index == 2)]
    result = compare(live, play)
    n = result['points_compared']
    assert result['label_agreement'] == pytest.approx(1 - 100 / n)
    assert result['maps_playback'] == result['maps_live'] - 1


def test_scans_near_the_end_are_not_compared():
    live = synthetic.straight_log(length=20.0)
    play = copy.deepcopy(live)
    last = max(s['stamp'] for s in play.scans)
    play.scans = [s for s in play.scans if s['stamp'] != last]
    result = compare(live, play)
    assert result['scans_live'] == result['scans_playback']


def test_reordered_points_are_matched_by_position():
    rng = np.random.default_rng(0)
    a = np.column_stack([rng.uniform(0, 10, (500, 3)), rng.integers(1, 4, 500)])
    b = a[rng.permutation(500)]
    assert label_agreement(a, b) == (1.0, 500)
    assert label_agreement(a, b[:250])[0] == pytest.approx(0.5)
    assert np.isnan(label_agreement(a, None)[0])
