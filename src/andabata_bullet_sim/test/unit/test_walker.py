"""The walker: a capsule moved along its polyline in sim time, seen by the lidar, touching."""
import math

import numpy as np
import pybullet as pb
import pytest
from andabata_msgs.msg import ObjectClass, PointLabel

from andabata_bullet_sim import config, world
from andabata_bullet_sim.simulator import Simulator

WALK = {'class': 'walker', 'points': [[0, -4], [0, 4]], 'speed': 1.0}


@pytest.mark.parametrize('fields, words', [
    ({'points': [[0, 0]]}, ['points', 'at least two']),
    ({'points': [[1, 1], [1, 1]]}, ['points', 'zero length']),
    ({'points': [[0, 0], [99, 0]]}, ['outside']),
    ({'speed': 0}, ['speed', '> 0']),
    ({'speed': 'fast'}, ['speed', 'number']),
    ({'radius': -0.2}, ['radius']),
    ({'height': 0.4}, ['height', 'diameter']),
    ({'mode': 'zigzag'}, ['mode', 'back_and_forth, loop']),
    ({'start_delay': -1}, ['start_delay', '>= 0']),
    ({'colour': 'red'}, ['colour']),
])
def test_bad_walker_fields_are_named(fields, words):
    with pytest.raises(world.WorldError) as e:
        world.parse_world({'extent': [20, 20], 'objects': [dict(WALK, **fields)]}, 'w.yaml')
    for w in ['w.yaml', 'objects[0] (walker)'] + words:
        assert w in str(e.value)


def walker(**fields):
    return world.parse_world({'extent': [20, 20], 'objects': [dict(WALK, **fields)]},
                             'w.yaml').objects[0]


def test_walker_defaults():
    o = walker()
    assert (o['radius'], o['height'], o['mode'], o['start_delay']) == \
        (0.25, 1.75, 'back_and_forth', 0.0)


@pytest.mark.parametrize('t, xy', [(0.0, (0, -4)), (2.0, (0, -2)), (8.0, (0, 4)),
                                   (9.5, (0, 2.5)), (16.0, (0, -4)), (18.0, (0, -2))])
def test_back_and_forth_turns_round_at_the_ends(t, xy):
    assert walker_at(walker(), t) == pytest.approx(xy)


def walker_at(o, t):
    return world.walker_position(o, t)


L = 3 + math.sqrt(5)  # the loop (0, 0) -> (2, 0) -> (2, 1) -> back to (0, 0)


@pytest.mark.parametrize('t, xy', [(0.0, (0, 0)), (1.0, (0, 0)), (2.0, (1, 0)), (4.0, (2, 1)),
                                   (5.0, (2 - 2 / math.sqrt(5), 1 - 1 / math.sqrt(5))),
                                   (1.0 + L, (0, 0)), (1.5 + L, (0.5, 0))])
def test_loop_closes_and_start_delay_waits(t, xy):
    o = walker(points=[[0, 0], [2, 0], [2, 1]], mode='loop', start_delay=1.0)
    assert world.walker_path_length(o) == pytest.approx(L)
    assert walker_at(o, t) == pytest.approx(xy, abs=1e-9)


def make_sim(objects, start=(-3.0, 0.0, 0.0)):
    w = world.parse_world({'extent': [20, 20], 'objects': objects}, 'w.yaml')
    return Simulator(w, config.DEFAULT_URDF, config.load_robot_config(), config.load_sim_config(),
                     noise=False, start=start)


def test_the_capsule_is_where_the_walker_is_and_the_lidar_sees_it():
    sim = make_sim([WALK])
    obj = sim.world.objects[0]
    uid = sim.scene.walkers[0][0]
    rays = {}
    cast = sim.scanner.cast

    def recording_cast(origins, dirs):
        rays['o'], rays['d'] = origins, dirs
        return cast(origins, dirs)
    sim.scanner.cast = recording_cast
    seen = 0
    for _ in range(3 * 40):  # 3 s: the scanner sweeps (almost) a whole half turn
        out = {}
        while 'scan' not in out:
            out = sim.step()
        pos = np.array(pb.getBasePositionAndOrientation(uid, physicsClientId=sim.cid)[0])
        assert pos[:2] == pytest.approx(walker_at(obj, sim.time), abs=1e-9)
        assert pos[2] == pytest.approx(obj['height'] / 2)
        s = out['scan']
        hit = s.classes == ObjectClass.WALKER
        assert (s.labels[hit] == PointLabel.NONTRAVERSABLE).all()
        if hit.any():  # the returns lie on the capsule where it is now
            p = rays['o'][hit] + rays['d'][hit] * s.ranges[hit, None]
            r = obj['radius']  # distance to the capsule's axis, from z = r to height - r
            axis_z = np.clip(p[:, 2], r, obj['height'] - r)
            d = np.linalg.norm(p - np.column_stack([np.full((len(p), 2), pos[:2]), axis_z]),
                               axis=1)
            assert np.all(np.abs(d - r) < 0.03)
            seen += 1
    assert seen >= 5
    sim.close()


def test_walker_into_a_parked_robot_is_a_collision():
    sim = make_sim([dict(WALK, points=[[-3, -4], [-3, 4]], speed=1.2)])
    names = set()
    for _ in range(6 * sim.rate):
        out = sim.step()
        names |= {(c[0], c[1]) for c in out.get('collisions', ())}
    assert ('walker_0', ObjectClass.WALKER) in names
    sim.close()
