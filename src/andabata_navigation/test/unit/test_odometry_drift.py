"""The evaluation tool's drift arithmetic (bench/odometry_drift.py)."""
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'bench'))
from odometry_drift import drift  # noqa: E402


def test_drift_is_error_over_distance_relative_to_the_starts():
    t = np.linspace(0.0, 100.0, 1001)
    truth = np.column_stack([5.0 + 0.3 * t, -2.0 + 0.0 * t])      # starts away from the origin
    odom = np.column_stack([0.3 * t * 1.02, 0.0 * t])             # 2 % long
    d = drift(t, odom, t, truth)
    assert d['navigation.odometry_distance_m'] == pytest.approx(30.0)
    assert d['navigation.odometry_drift_percent'] == pytest.approx(2.0)


def test_no_overlap_or_no_motion_raise():
    t = np.linspace(0.0, 1.0, 11)
    xy = np.zeros((11, 2))
    with pytest.raises(ValueError, match='overlap'):
        drift(t, xy, t + 5.0, xy)
    with pytest.raises(ValueError, match='did not move'):
        drift(t, xy, t, xy)
