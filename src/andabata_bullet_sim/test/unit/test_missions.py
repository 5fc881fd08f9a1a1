"""The shipped missions fit the default world: waypoints and start clear of every obstacle."""
import math
import os

import numpy as np
import pytest
import yaml

from andabata_bullet_sim import config, generator, world

MISSIONS = os.path.join(config.package_path('andabata_bringup'), 'missions')


def footprint(o):
    """(x, y, radius) discs covering an object on the ground."""
    c = o['class']
    if c in ('fence', 'barrier'):
        pts = np.asarray(o['points'])
        out = []
        for a, b in zip(pts[:-1], pts[1:]):
            for s in np.linspace(0, 1, 20):
                p = a + s * (b - a)
                out.append((p[0], p[1], 0.3))
        return out
    if c == 'rock' or c == 'box':
        return [(o['x'], o['y'], math.hypot(*o['size'][:2]) / 2)]
    if c == 'ditch':
        return [(o['x'], o['y'], math.hypot(o['length'], o['width']) / 2)]
    if c == 'tree':
        return [(o['x'], o['y'], o['trunk_radius'])]
    return [(o['x'], o['y'], o['radius'])]


@pytest.mark.parametrize('name, min_length', [('short.yaml', 20.0), ('three_waypoints.yaml', 150.0)])
def test_mission_is_feasible_in_the_default_world(name, min_length):
    with open(os.path.join(MISSIONS, name)) as f:
        m = yaml.safe_load(f)
    w = world.load_world(config.DEFAULT_WORLD)
    pts = [(m['start']['x'], m['start']['y'])] + [(p['east'], p['north']) for p in m['waypoints']]
    length = sum(math.dist(a, b) for a, b in zip(pts[:-1], pts[1:]))
    assert length >= min_length
    discs = [d for o in w.objects for d in footprint(o)]
    for x, y in pts:
        assert abs(x) < w.extent[0] / 2 - 2 and abs(y) < w.extent[1] / 2 - 2
        for dx, dy, r in discs:
            assert math.hypot(x - dx, y - dy) > r + 1.5, (name, (x, y), (dx, dy))
    assert m.get('proximity_radius', 3.0) > 0


def test_short_mission_passes_one_obstacle():
    with open(os.path.join(MISSIONS, 'short.yaml')) as f:
        m = yaml.safe_load(f)
    a = np.array([m['start']['x'], m['start']['y']])
    b = np.array([m['waypoints'][0]['east'], m['waypoints'][0]['north']])
    w = world.load_world(config.DEFAULT_WORLD)
    on_line = [o['name'] for o in w.objects for (x, y, r) in footprint(o)
               if generator._dist_to_segment((x, y), a, b) < r + 0.5]
    assert set(on_line) == {'landmark_rock'}
