import os

import pytest

from andabata_bullet_sim import config, world
from andabata_bullet_sim.simulator import Simulator


@pytest.fixture
def flat_sim():
    def make(**kw):
        w = world.parse_world({'extent': [50, 50]}, 'flat.yaml')
        return Simulator(w, config.DEFAULT_URDF, config.load_robot_config(),
                         config.load_sim_config(), **kw)
    sims = []

    def factory(**kw):
        s = make(**kw)
        sims.append(s)
        return s
    yield factory
    for s in sims:
        s.close()


@pytest.fixture
def tmp_world(tmp_path):
    def write(text, name='w.yaml'):
        p = os.path.join(str(tmp_path), name)
        with open(p, 'w') as f:
            f.write(text)
        return p
    return write
