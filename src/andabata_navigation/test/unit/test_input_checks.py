"""The reasons the navigation nodes give for dropping a message (input_checks)."""
import math

import numpy as np

from andabata_navigation.input_checks import (POINT_LABELS, direction_problem, frame_problem,
                                              goal_problem, label_problem, pose_problem,
                                              stamp_problem)

NAN, INF = float('nan'), float('inf')


def test_stamps():
    assert stamp_problem(10.0, 10.0, 1.0) == ''
    assert stamp_problem(10.9, 10.0, 1.0) == ''
    assert stamp_problem(1.0, 10.0, 1.0) == ''            # old: the consumer's timeout decides
    assert 'ahead of the clock' in stamp_problem(1010.0, 10.0, 1.0)
    assert stamp_problem(0.0, 10.0, 1.0) == ''
    assert stamp_problem(0.0, 10.0, 1.0, zero_ok=False) == 'stamped zero'
    assert stamp_problem(0.0, 0.0, 1.0, zero_ok=False) == ''   # the clock has not started


def test_frames():
    assert frame_problem('odom', 'odom') == ''
    assert frame_problem('/odom', 'odom') == ''
    assert frame_problem('map', 'odom') == "frame 'map', expected 'odom'"


def test_poses():
    assert pose_problem((1.0, 2.0, 0.0), (0.0, 0.0, math.sin(0.3), math.cos(0.3))) == ''
    assert 'not finite' in pose_problem((NAN, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    assert 'not finite' in pose_problem((0.0, INF, 0.0), (0.0, 0.0, 0.0, 1.0))
    assert 'unit quaternion' in pose_problem((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 2.0))
    assert 'unit quaternion' in pose_problem((0.0, 0.0, 0.0), (0.0, 0.0, NAN, 1.0))


def test_goals():
    assert goal_problem(True, True, 0.5, 5.0, 0.0) == ''
    assert goal_problem(False, False, NAN, NAN, 0.0) == ''    # no goal: NaN as documented
    assert goal_problem(True, False, NAN, NAN, 0.0) == ''     # no fix yet: not valid
    assert 'valid goal' in goal_problem(True, True, NAN, 5.0, 0.0)
    assert 'valid goal' in goal_problem(True, True, 0.5, -1.0, 0.0)
    assert 'speed' in goal_problem(True, True, 0.5, 5.0, NAN)
    assert 'speed' in goal_problem(True, True, 0.5, 5.0, -0.2)


def test_directions():
    assert direction_problem(True, 0.3, 0.1) == ''
    assert direction_problem(False, NAN, 0.1) == ''
    assert 'valid direction' in direction_problem(True, NAN, 0.1)
    assert 'valid direction' in direction_problem(True, 0.3, INF)


def test_labels():
    assert label_problem(np.array(POINT_LABELS * 3, dtype=np.uint32)) == ''
    assert label_problem(np.array([], dtype=np.uint32)) == ''
    problem = label_problem(np.array([1, 77, 2, 200], dtype=np.uint32))
    assert problem.startswith('labels [77, 200] are no PointLabel')
