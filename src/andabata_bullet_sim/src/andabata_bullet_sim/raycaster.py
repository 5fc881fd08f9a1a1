"""Ray casting of the scanner's beams in pybullet, with the two shortcuts that keep its hits.

Beams that provably rise above everything solid in range are not cast (sky_beams), and the
others are cast first to just past where they hit in the previous scan (ray_test's guess):
test_simulator's test_shortcut_ray_casting_finds_the_hits_of_plain_casting checks that both
give the hits of one plain rayTestBatch to range_max.
"""
import math
from itertools import chain, compress
from operator import itemgetter

import numpy as np
import pybullet as pb

# collision filter groups: rays only see SOLID; grass is physical but seen by the lidar model
RAY_GROUP, SOLID, GRASS, ROBOT = 1, 2, 4, 8
# a ray with a guessed hit distance d is first cast to GUESS_FACTOR d + GUESS_MARGIN [m]
GUESS_FACTOR, GUESS_MARGIN = 1.05, 0.1
TOP_MARGIN = 0.01  # [m] added to the bounds of what rays can hit, for rounding


def raw_ray_test(cid, origins, ends):
    """pybullet's batched ray test as arrays: body uid (-1 none), hit fraction, hit normal
    (zero where nothing is hit). Only the hits' tuples are unpacked: most beams see the sky."""
    res = pb.rayTestBatch(origins, ends, collisionFilterMask=SOLID, physicsClientId=cid)
    n = len(res)
    uids = np.fromiter(map(itemgetter(0), res), np.int64, n)
    frac = np.ones(n)
    normals = np.zeros((n, 3))
    hit = uids >= 0
    m = int(np.count_nonzero(hit))
    if m:
        got = list(compress(res, hit.tolist()))
        frac[hit] = np.fromiter(map(itemgetter(2), got), float, m)
        normals[hit] = np.fromiter(chain.from_iterable(map(itemgetter(4), got)), float,
                                   3 * m).reshape(m, 3)
    return uids, frac, normals


def ray_test(cid, origins, dirs, rmax, guess=None):
    """Closest hit of each ray (unit dirs) within rmax: body uid (-1 none), distance (inf none),
    normal.

    guess: per ray, a distance where it is expected to hit (the previous scan's; inf unknown).
    Such a ray is cast first to a little beyond it and, only if that finds nothing, on from
    there to rmax: the same closest hit as one cast to rmax, but Bullet walks a height field
    along the whole ray, under the ground too, so a ray stopped near its hit is about half
    the cost.
    """
    n = len(origins)
    reach = np.full(n, float(rmax))
    if guess is not None:
        np.minimum(reach, GUESS_FACTOR * guess + GUESS_MARGIN, out=reach)
    uids, frac, nrm = raw_ray_test(cid, origins, origins + dirs * reach[:, None])
    t = np.where(uids >= 0, frac * reach, np.inf)
    again = np.nonzero((uids < 0) & (reach < rmax))[0]
    if len(again):
        start = origins[again] + dirs[again] * reach[again, None]
        u2, f2, n2 = raw_ray_test(cid, start, origins[again] + dirs[again] * rmax)
        uids[again] = u2
        t[again] = np.where(u2 >= 0, reach[again] + f2 * (rmax - reach[again]), np.inf)
        nrm[again] = n2
    return uids, t, nrm


def sky_beams(origins, dirs, range_max, object_tops, terrain_tops=None):
    """Beams that provably hit nothing solid (most of the upper half of a scan), so that
    they need not be cast. Exact, not a heuristic: a beam from height z0 with slope
    dz / dh stays above height z_top beyond horizontal distance (z_top - z0) dh / dz,
    so it misses a column of top z_top at distance >= d if dz d > (z_top - z0) dh.
    Columns lower than the scanner are dropped first; of the rest only those near the scanning
    plane count, on the beam's side of the scanner. How far the origins move (spread) and the
    plane turns (sin_a) during the scan is bounded from the beams themselves.

    object_tops: (m, 4) rows of centre x, y, half diagonal, top z of each solid object;
    terrain_tops: None for a plane at z = 0, else (top grid (ny, nx), its columns' x (nx,),
    its rows' y (ny,), half diagonal of a block).
    """
    dz = dirs[:, 2]
    up = dz > 0.0
    ox, oy, oz = origins[:, 0], origins[:, 1], origins[:, 2]
    o0x, o0y = ox[0], oy[0]
    spread = math.hypot(ox.max() - ox.min(), oy.max() - oy.min()) + 1e-6
    z0 = oz.min()
    reach = range_max + spread
    ob = object_tops[object_tops[:, 3] > z0]
    cx, cy, hd, top = ob[:, 0], ob[:, 1], ob[:, 2], ob[:, 3]
    if terrain_tops is not None:
        top_grid, top_x, top_y, top_hd = terrain_tops
        r = reach + top_hd
        i0, i1 = np.searchsorted(top_x, (o0x - r, o0x + r))
        j0, j1 = np.searchsorted(top_y, (o0y - r, o0y + r))
        win = top_grid[j0:j1, i0:i1]
        jj, ii = np.nonzero(win > z0)
        if len(jj):
            cx = np.concatenate([cx, top_x[ii + i0]])
            cy = np.concatenate([cy, top_y[jj + j0]])
            hd = np.concatenate([hd, np.full(len(jj), top_hd)])
            top = np.concatenate([top, win[jj, ii]])
    elif z0 <= TOP_MARGIN:  # a plane at z = 0 level with (or above) the scanner
        return np.zeros(len(dirs), bool)
    if not len(cx):
        return up
    dx, dy = dirs[:, 0], dirs[:, 1]
    dh = np.maximum(np.hypot(dx, dy), 1e-300)
    k = int(np.argmax(np.abs(dz) < 0.7))  # a beam near the horizontal...
    ux, uy = dx[k] / dh[k], dy[k] / dh[k]  # ...gives the plane's horizontal direction
    along = dx * ux + dy * uy
    sin_a = float(np.max(np.abs(dx * uy - dy * ux) / dh))  # how much the plane turns
    rx, ry = cx - o0x, cy - o0y
    dist = np.hypot(rx, ry)
    hd = hd + spread
    dmin = dist - hd
    near = (dmin < reach) & (np.abs(rx * uy - ry * ux) - hd <= (dist + hd) * sin_a)
    a_c = rx * ux + ry * uy
    slope = np.where(dmin > 0, (top - z0) / np.maximum(dmin, 1e-300), np.inf)
    k_front = np.max(slope[near & (a_c + hd > 0)], initial=0.0)
    k_back = np.max(slope[near & (a_c - hd < 0)], initial=0.0)
    kb = np.where(along > 0, k_front, k_back)
    kb[np.abs(along) <= 1e-9] = max(k_front, k_back)
    return up & (dz > kb * dh)  # kb = inf: never free
