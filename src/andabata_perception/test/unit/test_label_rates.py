"""Runtime label rates per distance band (andabata_perception.label_rates)."""
import numpy as np
import pytest

from andabata_msgs.msg import PointLabel
from andabata_perception.label_rates import LabelTally, match_classified

T, N, I = PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE, PointLabel.INDEFINITE


def test_counts_per_band_from_the_robot():
    t = LabelTally()
    centre = (10.0, -5.0)
    xy = np.array([[11.0, -5.0], [10.0, -2.0], [10.0, -2.5], [15.0, -5.0], [10.0, 2.0], [30.0, 0.0]])
    truth = np.array([T, T, N, T, N, T])
    pred = np.array([N, T, T, I, T, N])
    t.add(xy, truth, pred, centre)
    rows = t.rows()
    assert rows[0][2:] == (1, 1.0, 0, None)          # 1 m: ground labelled red
    assert rows[1][2:] == (1, 0.0, 1, 1.0)           # 3 m and 2.5 m
    assert rows[2][2:] == (1, 0.0, 0, None)          # 5 m, indefinite: not red
    assert rows[3][2:] == (0, None, 1, 1.0)          # 7 m obstacle labelled green
    assert t.clouds == 1 and sum(r[2] for r in rows) == 3   # 20 m ignored
    assert t.false_red(8.0) == 1.0
    assert t.missed(4.0) == 1.0


def test_pooled_missed_and_worst_false_red_and_merge():
    a, b = LabelTally(), LabelTally()
    a.add([[1, 0], [1, 0], [3, 0]], [N, N, T], [T, N, N], (0, 0))
    b.add([[3, 0], [3, 0], [5, 0], [5, 0]], [N, N, T, T], [N, N, N, T], (0, 0))
    a.add_tally(b)
    assert a.clouds == 2
    assert a.missed(4.0) == pytest.approx(1 / 4)
    assert a.false_red(8.0) == pytest.approx(1.0)   # the 2-4 m band: 1 of 1
    assert LabelTally.from_dict(a.to_dict()).rows() == a.rows()
    assert '| 2-4 m | 1 | 100.0 % | 2 | 0.0 % |' in a.table()
    with pytest.raises(ValueError, match='bands differ'):
        a.add_tally(LabelTally((0.0, 1.0)))


def test_bad_input_raises():
    with pytest.raises(ValueError, match='increasing'):
        LabelTally((0.0, 2.0, 1.0))
    with pytest.raises(ValueError, match='3 points, 2 true labels'):
        LabelTally().add(np.zeros((3, 2)), [T, T], [T, T, T], (0, 0))


def test_classified_points_must_be_the_feature_points_in_order():
    f = np.random.default_rng(0).normal(size=(5, 3))
    assert list(match_classified(f, np.vstack([f, np.ones((2, 3))]))) == list(range(5))  # appended
    with pytest.raises(ValueError, match='same order'):
        match_classified(f, f[::-1])
    with pytest.raises(ValueError, match='4 points'):
        match_classified(f, f[:4])
