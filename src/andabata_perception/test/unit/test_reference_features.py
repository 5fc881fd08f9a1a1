"""The C++ core (through its benchmark binary), with each search backend, and the numpy/scipy
reference compute the same features on the same cloud: the benchmark compares like with like."""
import os
import subprocess

import numpy as np
import pytest

from andabata_perception.reference_features import NAMES, compute_features

WS = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..', '..'))
BINARY = os.path.join(WS, 'devel', 'lib', 'andabata_perception', 'perception_core_bench')


def scene(seed=0):
    rng = np.random.default_rng(seed)
    ground = np.column_stack([rng.uniform(-14, 14, 6000), rng.uniform(-14, 14, 6000), rng.normal(0, 0.01, 6000)])
    wall = np.column_stack([np.full(1500, 4.0) + rng.normal(0, 0.01, 1500), rng.uniform(-2, 2, 1500),
                            rng.uniform(0, 1.5, 1500)])
    blob = rng.normal([0, -5, 0.5], 0.2, (800, 3))
    return np.concatenate([ground, wall, blob]).astype(np.float32)


BACKENDS = ['nanoflann', 'kdtree', 'octree']


@pytest.fixture(scope='module', params=BACKENDS)
def both(request, tmp_path_factory):
    if not os.path.exists(BINARY):
        pytest.fail('%s missing: build the workspace first (make build)' % BINARY)
    xyz = scene()
    centre = np.array([0.0, 0.0, 0.73])
    tmp = tmp_path_factory.mktemp('features')
    xyz.tofile(str(tmp / 'cloud.f32'))
    subprocess.run([BINARY, 'features', str(tmp / 'cloud.f32'), '0', '0', '0.73', '1', str(tmp / 'out.f32'),
                    request.param], check=True, capture_output=True)
    rows = np.fromfile(str(tmp / 'out.f32'), dtype=np.float32).reshape(-1, 2 + len(NAMES))
    return rows, compute_features(xyz, centre)


def test_same_points_and_validity(both):
    rows, (index, _, valid) = both
    assert (rows[:, 0].astype(int) == index).all()
    assert np.mean((rows[:, -1] != 0) == valid) > 0.995  # ties at the radius may differ
    assert 0.05 < 1 - valid.mean() < 0.95  # the scene has both valid and indefinite points


def test_same_feature_values(both):
    rows, (_, feats, valid) = both
    ok = valid & (rows[:, -1] != 0)
    diff = np.abs(rows[ok, 1:-1] - feats[ok])
    for j, name in enumerate(NAMES):
        assert np.percentile(diff[:, j], 99) < 1e-3, name
