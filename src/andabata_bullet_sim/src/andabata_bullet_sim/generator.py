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


class NoRoom(RuntimeError):
    """The seed's objects do not fit in the world; the message says which."""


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
        raise NoRoom('no room left for an object of radius %g m after 500 tries' % radius)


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


# --- cluttered and forest worlds (navigation benchmarks) ---------------------------------
GAP_MARGIN = 0.15      # [m] narrowest gaps: footprint width + this
CLUTTER_EXTENT = 30.0  # [m]
FOREST_EXTENT = 50.0   # [m]


def robot_half_width(urdf_path=None):
    """Half the width [m] of the robot's footprint, from the URDF's collision geometry (the
    navigation's footprint: one source of truth)."""
    from andabata_navigation.footprint import footprint_from_urdf, half_width
    from andabata_bullet_sim.config import DEFAULT_URDF
    with open(urdf_path or DEFAULT_URDF) as f:
        return half_width(footprint_from_urdf(f.read()))


def _post_wall(rng, a, b, name, gap=None, gap_at=None, gap_width=None):
    """Posts 0.1-0.3 m thick from a to b, 0.1-0.25 m apart (closed for the robot); with gap,
    one opening gap_width [m] wide between post surfaces, centred gap_at [m] from a."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    length = float(np.linalg.norm(b - a))
    u = (b - a) / length
    radius = rng.uniform(0.05, 0.15)
    spacing = 2 * radius + rng.uniform(0.10, 0.25)
    height = rng.uniform(1.0, 2.0)
    if gap:   # posts up to the opening, then from its far side on
        before = np.arange(gap_at - gap_width / 2 - radius, radius - 1e-9, -spacing)[::-1]
        after = np.arange(gap_at + gap_width / 2 + radius, length - radius + 1e-9, spacing)
        along = np.concatenate([before, after])
    else:
        along = np.arange(radius, length - radius + 1e-9, spacing)
    posts = []
    for s in along:
        p = a + s * u
        posts.append({'class': 'cylinder', 'name': '%s_%d' % (name, len(posts)),
                      'x': _r(p[0]), 'y': _r(p[1]), 'radius': _r(radius, 3),
                      'height': _r(height), 'z': 0.0})
    return posts


def _wall(rng, a, b, name):
    """A closed wall: posts or a fence."""
    if rng.uniform() < 0.5:
        return _post_wall(rng, a, b, name)
    return [{'class': 'fence', 'name': name, 'points': [[_r(a[0]), _r(a[1])],
                                                        [_r(b[0]), _r(b[1])]],
             'height': 1.2, 'thickness': 0.05}]


def generate_clutter(seed, half_width):
    """Flat ground, a corridor 3-5 m wide walled by posts or fences, cross walls with one gap
    of the footprint width + 0.15-0.5 m or a baffle from one side, thin posts and trunks
    inside; start and goal 10-20 m apart along it."""
    rng = np.random.RandomState(seed)
    yaw = rng.uniform(-math.pi, math.pi)
    width = rng.uniform(3.0, 5.0)
    dist = rng.uniform(10.0, 20.0)
    length = dist + 6.0                      # 3 m of corridor behind the start and the goal
    axis, side = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw),
                                                                     math.cos(yaw)])

    def at(s, t):                            # corridor coordinates: s along, t across
        return axis * (s - length / 2) + side * t

    start, goal = at(3.0, 0.0), at(3.0 + dist, 0.0)
    objects = []
    h = width / 2
    objects += _wall(rng, at(0, -h), at(length, -h), 'wall_right')
    objects += _wall(rng, at(0, h), at(length, h), 'wall_left')
    objects += _wall(rng, at(0, -h), at(0, h), 'wall_back')
    objects += _wall(rng, at(length, -h), at(length, h), 'wall_front')
    min_gap = 2 * half_width + GAP_MARGIN
    n_cross = rng.randint(1, 3)
    crossings = np.sort(rng.uniform(6.0, 3.0 + dist - 3.0, n_cross))
    for k, s in enumerate(crossings):
        if k and s - crossings[k - 1] < 2.5:
            continue
        if rng.uniform() < 0.6:
            gap = rng.uniform(min_gap, min_gap + 0.35)
            gap_at = rng.uniform(gap / 2 + 0.3, width - gap / 2 - 0.3)
            objects += _post_wall(rng, at(s, -h), at(s, h), 'gap_wall_%d' % k, True,
                                  gap_at, gap)
        else:
            opening = rng.uniform(1.2, 2.0)
            t0, t1 = (-h, h - opening) if rng.uniform() < 0.5 else (-h + opening, h)
            objects += _wall(rng, at(s, t0), at(s, t1), 'baffle_%d' % k)
    for k in range(rng.randint(3, 9)):
        for _ in range(50):
            s, t = rng.uniform(1.0, length - 1.0), rng.uniform(-h + 0.6, h - 0.6)
            p = at(s, t)
            if (np.linalg.norm(p - start) > 1.5 and np.linalg.norm(p - goal) > 1.5
                    and np.min(np.abs(crossings - s)) > 1.2):
                break
        else:
            continue
        radius = _r(rng.uniform(0.05, 0.15), 3)
        if rng.uniform() < 0.5:
            objects.append({'class': 'cylinder', 'name': 'post_%d' % k, 'x': _r(p[0]),
                            'y': _r(p[1]), 'radius': radius, 'height': _r(rng.uniform(1.0, 2.0)),
                            'z': 0.0})
        else:
            canopy = rng.uniform(0.8, 1.5)
            objects.append({'class': 'tree', 'name': 'trunk_%d' % k, 'x': _r(p[0]),
                            'y': _r(p[1]), 'trunk_radius': radius,
                            'trunk_height': _r(canopy + rng.uniform(2.0, 3.0)),
                            'canopy_radius': _r(canopy),
                            'canopy_height': _r(canopy + rng.uniform(2.0, 3.0))})
    return {
        'name': 'clutter_%d' % seed,
        'extent': [CLUTTER_EXTENT, CLUTTER_EXTENT],
        'datum': {'latitude': 36.7153, 'longitude': -4.4785, 'altitude': 0.0},
        'terrain': {'type': 'flat'},
        'start': {'x': _r(start[0]), 'y': _r(start[1]), 'yaw': _r(yaw, 3)},
        'goal': {'x': _r(goal[0]), 'y': _r(goal[1])},
        'objects': objects,
    }


def generate_forest(seed, half_width):
    """Natural terrain (1.5 m of relief) with a dense stand of trees between the start and a
    goal 10-20 m away: trunks 0.1-0.3 m thick, trunk surfaces at least the footprint width +
    0.15 m apart, canopies at least 1.6 m above the ground; a few rocks."""
    rng = np.random.RandomState(seed)
    yaw = rng.uniform(-math.pi, math.pi)
    dist = rng.uniform(10.0, 20.0)
    axis = np.array([math.cos(yaw), math.sin(yaw)])
    start, goal = -axis * dist / 2, axis * dist / 2
    min_gap = 2 * half_width + GAP_MARGIN
    objects = []
    trees = []
    for _ in range(4000):
        if len(trees) >= int(rng.uniform(0.10, 0.16) * (dist + 8) * 14):
            break
        p = rng.uniform(-1, 1, 2) * [dist / 2 + 4, 7]
        p = p[0] * axis + p[1] * np.array([-axis[1], axis[0]])
        r = rng.uniform(0.05, 0.15)
        if np.linalg.norm(p - start) < 1.5 + r or np.linalg.norm(p - goal) < 1.5 + r:
            continue
        spacing = min_gap + rng.uniform(0.0, 1.5)
        if any(math.hypot(p[0] - q[0], p[1] - q[1]) < r + qr + spacing for q, qr in trees):
            continue
        trees.append((p, r))
    for k, (p, r) in enumerate(trees):
        canopy = rng.uniform(1.0, 2.2)
        ch = canopy + rng.uniform(1.6, 2.5)
        objects.append({'class': 'tree', 'name': 'tree_%d' % k, 'x': _r(p[0]), 'y': _r(p[1]),
                        'trunk_radius': _r(r, 3), 'trunk_height': _r(ch),
                        'canopy_radius': _r(canopy), 'canopy_height': _r(ch)})
    for k in range(3):
        size = [_r(rng.uniform(0.6, 1.2)), _r(rng.uniform(0.5, 1.0)), _r(rng.uniform(0.5, 0.9))]
        p = rng.uniform(-1, 1, 2) * [dist / 2 + 4, 7]
        p = p[0] * axis + p[1] * np.array([-axis[1], axis[0]])
        if (min(np.linalg.norm(p - start), np.linalg.norm(p - goal)) < 3.0
                or any(np.linalg.norm(p - q) < qr + 1.0 + min_gap for q, qr in trees)):
            continue
        objects.append({'class': 'rock', 'name': 'rock_%d' % k, 'x': _r(p[0]), 'y': _r(p[1]),
                        'size': size, 'yaw': _r(rng.uniform(0, math.pi), 3),
                        'seed': int(rng.randint(1 << 30))})
    return {
        'name': 'forest_%d' % seed,
        'extent': [FOREST_EXTENT, FOREST_EXTENT],
        'datum': {'latitude': 36.7153, 'longitude': -4.4785, 'altitude': 0.0},
        'terrain': {'type': 'procedural', 'seed': int(seed), 'relief': 1.5, 'hills': 14,
                    'sigma_min': 6.0, 'sigma_max': 10.0, 'resolution': 0.2},
        'start': {'x': _r(start[0]), 'y': _r(start[1]), 'yaw': _r(yaw, 3)},
        'goal': {'x': _r(goal[0]), 'y': _r(goal[1])},
        'objects': objects,
    }


KINDS = ('natural', 'clutter', 'forest')


def generate(kind, seed, urdf_path=None):
    """The world mapping of a kind and seed; clutter and forest worlds are proven passable for
    the robot's footprint (passability.Impassable otherwise)."""
    if kind == 'natural':
        return generate_world(seed)
    if kind not in KINDS:
        raise ValueError('unknown kind %r (known: %s)' % (kind, ', '.join(KINDS)))
    from andabata_bullet_sim.passability import check_passable
    from andabata_bullet_sim.world import parse_world
    half_width = robot_half_width(urdf_path)
    data = (generate_clutter if kind == 'clutter' else generate_forest)(seed, half_width)
    world = parse_world(data, '%s_%d' % (kind, seed))   # validated as the loader will
    start, goal = data['start'], data['goal']
    check_passable(world.objects, world.extent, (start['x'], start['y']),
                   (goal['x'], goal['y']), half_width)
    return data


def world_yaml(seed, kind='natural'):
    if kind == 'natural':
        header = ('# Generated by: generate_world --seed %d (andabata_bullet_sim). Schema: '
                  'package README.\n' % seed)
    else:
        header = ('# Generated by: generate_world --kind %s --seed %d (andabata_bullet_sim). '
                  'Schema: package README.\n' % (kind, seed))
    return header + yaml.safe_dump(generate(kind, seed), sort_keys=False,
                                   default_flow_style=None)


def main(argv=None):
    import argparse
    import sys
    from andabata_bullet_sim.passability import Impassable
    ap = argparse.ArgumentParser(description='Write a world file: natural (50 m x 50 m, like '
                                 'the paper\'s), clutter (posts and corridors) or forest.')
    ap.add_argument('--seed', type=int, required=True)
    ap.add_argument('--kind', choices=KINDS, default='natural')
    ap.add_argument('--out', help='output YAML (default: stdout)')
    args = ap.parse_args(argv)
    try:
        text = world_yaml(args.seed, args.kind)
    except Impassable as err:
        print('generate_world: --kind %s --seed %d is not passable for the robot: %s; not '
              'written (try another seed)' % (args.kind, args.seed, err), file=sys.stderr)
        return 2
    except NoRoom as err:
        print('generate_world: --kind %s --seed %d: %s; not written (try another seed)'
              % (args.kind, args.seed, err), file=sys.stderr)
        return 2
    if args.out:
        with open(args.out, 'w') as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0
