"""generate_world: 50 m x 50 m natural worlds like the paper's, deterministic in the seed.

Hills (procedural terrain, >= 2 m of relief), ditches >= 0.5 m deep, big rocks, trees whose
canopy overhangs free ground, a fence, a barrier, tall grass and puddles. Keep-out circles
around the anchors used by the shipped missions (corners, start, the short mission's line)
keep every mission feasible; a landmark rock sits in the middle of the short mission.
"""
import math

import numpy as np
import yaml

EXTENT = 50.0
# points the missions use: start, waypoints; kept free of objects (radius [m])
ANCHORS = [(-22.0, 5.0), (22.0, -22.0), (-22.0, 22.0), (22.0, 22.0), (-12.0, -12.0),
           (12.0, -12.0)]
ANCHOR_CLEARANCE = 4.0
SHORT_LINE = ((-12.0, -12.0), (12.0, -12.0))  # short mission: past the landmark rock at (0, -12)
LANDMARK = (0.0, -12.0)


def _dist_to_segment(p, a, b):
    p, a, b = np.asarray(p), np.asarray(a), np.asarray(b)
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * (b - a))))


class _Placer:
    def __init__(self, rng):
        self.rng = rng
        self.taken = [(LANDMARK[0], LANDMARK[1], 1.0)]

    def place(self, radius, margin=22.0):
        for _ in range(500):
            x, y = (float(v) for v in np.round(self.rng.uniform(-margin, margin, 2), 2))
            if any(math.hypot(x - ax, y - ay) < ANCHOR_CLEARANCE + radius for ax, ay in ANCHORS):
                continue
            if _dist_to_segment((x, y), *SHORT_LINE) < 3.0 + radius:
                continue
            if any(math.hypot(x - tx, y - ty) < tr + radius + 1.5 for tx, ty, tr in self.taken):
                continue
            self.taken.append((x, y, radius))
            return x, y
        raise RuntimeError('generate_world: no room left for an object of radius %g' % radius)


def _r(v, n=2):
    return float(round(float(v), n))


def generate_world(seed):
    """The world mapping for a seed (see the README's schema)."""
    rng = np.random.RandomState(seed)  # frozen streams: same seed, same file on any numpy
    pl = _Placer(rng)
    objects = [{'class': 'rock', 'name': 'landmark_rock', 'x': LANDMARK[0], 'y': LANDMARK[1],
                'size': [1.4, 1.2, 0.9], 'yaw': 0.3, 'seed': seed}]
    for i in range(4):
        length = rng.uniform(3.0, 6.0)
        x, y = pl.place(length / 2 + 0.5)
        objects.append({'class': 'ditch', 'x': x, 'y': y, 'length': _r(length),
                        'width': _r(rng.uniform(1.0, 1.5)), 'depth': _r(rng.uniform(0.6, 0.9)),
                        'yaw': _r(rng.uniform(0, math.pi), 3)})
    for i in range(8):
        size = [_r(rng.uniform(0.8, 1.6)), _r(rng.uniform(0.7, 1.4)), _r(rng.uniform(0.6, 1.2))]
        x, y = pl.place(max(size[:2]) / 2)
        objects.append({'class': 'rock', 'x': x, 'y': y, 'size': size,
                        'yaw': _r(rng.uniform(0, math.pi), 3), 'seed': int(rng.randint(1 << 30))})
    for i in range(6):
        canopy = rng.uniform(1.5, 2.5)
        x, y = pl.place(0.5)  # the canopy may overhang free ground: only the trunk is spaced
        trunk_h = canopy + rng.uniform(1.5, 2.5)
        objects.append({'class': 'tree', 'x': x, 'y': y,
                        'trunk_radius': _r(rng.uniform(0.15, 0.3)), 'trunk_height': _r(trunk_h),
                        'canopy_radius': _r(canopy), 'canopy_height': _r(trunk_h + 0.3)})
    for i in range(4):
        radius = rng.uniform(1.0, 2.2)
        x, y = pl.place(radius)
        objects.append({'class': 'grass', 'x': x, 'y': y, 'radius': _r(radius),
                        'height': _r(rng.uniform(0.8, 1.2)), 'density': 4.0})
    for i in range(3):
        radius = rng.uniform(1.0, 2.0)
        x, y = pl.place(radius)
        objects.append({'class': 'puddle', 'x': x, 'y': y, 'radius': _r(radius)})
    # a fence with one bend, and a straight barrier
    x, y = pl.place(4.5)
    a = rng.uniform(0, 2 * math.pi)
    b = a + rng.uniform(0.8, 1.6)
    p0 = (x - 4 * math.cos(a), y - 4 * math.sin(a))
    p2 = (x + 4 * math.cos(b), y + 4 * math.sin(b))
    clamp = lambda v: _r(max(-24.0, min(24.0, v)))  # noqa: E731
    objects.append({'class': 'fence', 'points': [[clamp(p0[0]), clamp(p0[1])], [x, y],
                                                 [clamp(p2[0]), clamp(p2[1])]], 'height': 1.2})
    x, y = pl.place(2.5)
    a = rng.uniform(0, math.pi)
    objects.append({'class': 'barrier', 'points': [
        [clamp(x - 2 * math.cos(a)), clamp(y - 2 * math.sin(a))],
        [clamp(x + 2 * math.cos(a)), clamp(y + 2 * math.sin(a))]], 'height': 1.0,
        'thickness': 0.3})
    return {
        'name': 'natural_%d' % seed,
        'extent': [EXTENT, EXTENT],
        'datum': {'latitude': 36.7153, 'longitude': -4.4785, 'altitude': 0.0},
        'terrain': {'type': 'procedural', 'seed': int(seed), 'relief': 2.5, 'hills': 14,
                    'sigma_min': 6.0, 'sigma_max': 10.0, 'resolution': 0.2},
        'start': {'x': ANCHORS[0][0], 'y': ANCHORS[0][1], 'yaw': 0.0},
        'objects': objects,
    }


def world_yaml(seed):
    header = ('# Generated by: generate_world --seed %d (andabata_bullet_sim). Schema: package '
              'README.\n' % seed)
    return header + yaml.safe_dump(generate_world(seed), sort_keys=False, default_flow_style=None)


def main(argv=None):
    import argparse
    import sys
    ap = argparse.ArgumentParser(description='Write a 50 m x 50 m natural world file.')
    ap.add_argument('--seed', type=int, required=True)
    ap.add_argument('--out', help='output YAML (default: stdout)')
    args = ap.parse_args(argv)
    text = world_yaml(args.seed)
    if args.out:
        with open(args.out, 'w') as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0
