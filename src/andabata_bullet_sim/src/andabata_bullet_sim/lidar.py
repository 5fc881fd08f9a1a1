"""Geometry of the spinning 2D scanner and the parts of its model that need no physics engine.

laser_link (see the URDF): x up along the spin axis, scanning plane = its xy plane, so beam
angle a points along (cos a, sin a, 0): a = 0 straight up, +-90 deg horizontal, the blind wedge
(|a| > 135 deg) straight down. The mount turns about the base's z axis by the joint angle phi.
"""
import math

import numpy as np


def beam_angles(angle_min, angle_max, beams):
    return np.linspace(angle_min, angle_max, beams)


def rodrigues(v, axis, angle):
    """Rotate row vectors v (n, 3) about a unit axis (3,) by angles (n,) [rad]."""
    return _rodrigues(np.ascontiguousarray(v.T), axis, np.cos(angle), np.sin(angle)).T


def _rodrigues(v, axis, c, s):
    """rodrigues() on column vectors v (3, n), with the angles' cosines and sines (n,)."""
    kx, ky, kz = axis
    vx, vy, vz = v
    kdv = (kx * vx + ky * vy + kz * vz) * (1.0 - c)
    out = np.empty_like(v)  # row by row: np.cross and (n, 3) layouts are slow at this size
    out[0] = vx * c + (ky * vz - kz * vy) * s + kx * kdv
    out[1] = vy * c + (kz * vx - kx * vz) * s + ky * kdv
    out[2] = vz * c + (kx * vy - ky * vx) * s + kz * kdv
    return out


def rotation_vector(r):
    """Axis (3,) and angle [rad] of a rotation matrix; atan2 keeps small angles accurate."""
    w = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    sin2 = np.linalg.norm(w)  # 2 sin(theta)
    theta = math.atan2(0.5 * sin2, 0.5 * (np.trace(r) - 1.0))
    if theta < 1e-12:
        return np.array([0.0, 0.0, 1.0]), 0.0
    if sin2 < 1e-9:  # theta ~ pi: axis from the symmetric part
        k = np.sqrt(np.maximum((np.diag(r) + 1.0) / 2.0, 0.0))
        return k / np.linalg.norm(k), theta
    return w / sin2, theta


class BeamGeometry:
    """World rays of one 2D scan, with the base pose interpolated across the scan's duration."""

    def __init__(self, angles, r_mount_laser, p_base_laser):
        d = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
        self.dirs_mount = d @ np.asarray(r_mount_laser).T  # beam directions at phi = 0
        self._dm = np.ascontiguousarray(self.dirs_mount.T)  # (3, n): rows are contiguous
        self.p_base_laser = np.asarray(p_base_laser, float)

    def rays(self, s, phi, p0, r0, p1, r1):
        """Origins and unit directions (n, 3) in the world.

        s: per-beam fraction in [0, 1] of the interval between base poses (p0, r0) and
        (p1, r1) (rotation matrices); phi: per-beam spin angle [rad].
        """
        c, sn = np.cos(phi), np.sin(phi)
        dx, dy, dz = self._dm
        d_base = np.empty_like(self._dm)  # about the spin axis (base z) by phi
        d_base[0] = c * dx - sn * dy
        d_base[1] = sn * dx + c * dy
        d_base[2] = dz
        axis, theta = rotation_vector(r0.T @ r1)
        p = self.p_base_laser
        if theta > 0.0:
            ca, sa = np.cos(s * theta), np.sin(s * theta)
            d_base = _rodrigues(d_base, axis, ca, sa)
            # the optical centre is one vector: rotate it (Rodrigues) term by term
            kxp = np.array([axis[1] * p[2] - axis[2] * p[1], axis[2] * p[0] - axis[0] * p[2],
                            axis[0] * p[1] - axis[1] * p[0]])  # np.cross is slow on 3-vectors
            o = ((r0 @ p)[:, None] * ca + (r0 @ kxp)[:, None] * sa
                 + (r0 @ axis * (axis @ p))[:, None] * (1.0 - ca))
        else:
            o = (r0 @ p)[:, None] * np.ones_like(s)
        o += (p1 - p0)[:, None] * s
        o += p0[:, None]
        return np.ascontiguousarray(o.T), np.ascontiguousarray((r0 @ d_base).T)


def cylinder_interval(o, d, cx, cy, r, z_lo, z_hi):
    """Entry and exit t of rays in vertical cylinders; shapes (n, m); exit < entry if missed."""
    ox = o[:, 0:1] - cx[None, :]
    oy = o[:, 1:2] - cy[None, :]
    dx, dy, dz = d[:, 0:1], d[:, 1:2], d[:, 2:3]
    a = dx * dx + dy * dy
    b = ox * dx + oy * dy
    c = ox * ox + oy * oy - r[None, :] ** 2
    disc = b * b - a * c
    with np.errstate(divide='ignore', invalid='ignore'):
        sq = np.sqrt(np.maximum(disc, 0.0))
        t0 = np.where(a > 1e-12, (-b - sq) / a, -np.inf)
        t1 = np.where(a > 1e-12, (-b + sq) / a, np.inf)
        # vertical ray inside the circle: always in; outside: never
        miss = (disc < 0) | ((a <= 1e-12) & (c > 0))
        z0 = (z_lo[None, :] - o[:, 2:3]) / dz
        z1 = (z_hi[None, :] - o[:, 2:3]) / dz
    zin = np.where(np.abs(dz) > 1e-12, np.minimum(z0, z1), -np.inf)
    zout = np.where(np.abs(dz) > 1e-12, np.maximum(z0, z1), np.inf)
    flat_out = (np.abs(dz) <= 1e-12) & ((o[:, 2:3] < z_lo[None, :]) | (o[:, 2:3] > z_hi[None, :]))
    t_in = np.maximum(np.maximum(t0, zin), 0.0)
    t_out = np.minimum(t1, zout)
    t_out = np.where(miss | flat_out, -1.0, t_out)
    return t_in, t_out


def sphere_interval(o, d, centres, radii):
    """Entry and exit t of unit-direction rays in spheres; shapes (n, m)."""
    oc = o[:, None, :] - centres[None, :, :]
    b = np.einsum('nmk,nk->nm', oc, d)
    c = np.einsum('nmk,nmk->nm', oc, oc) - radii[None, :] ** 2
    disc = b * b - c
    sq = np.sqrt(np.maximum(disc, 0.0))
    t_in = np.maximum(-b - sq, 0.0)
    t_out = np.where(disc < 0, -1.0, -b + sq)
    return t_in, t_out


def sample_volume_returns(t_in, t_out, density, t_limit, rng):
    """Exponential free paths through porous volumes (grass, foliage).

    Returns per ray the t of the nearest volume return before t_limit (inf if none) and the
    index of that volume (-1 if none).
    """
    n, m = t_in.shape
    best_t = np.full(n, np.inf)
    best_k = np.full(n, -1)
    if m == 0:
        return best_t, best_k
    hit = (t_out > t_in) & (t_in < t_limit[:, None])
    if not hit.any():
        return best_t, best_k
    rows, cols = np.nonzero(hit)
    t = t_in[rows, cols] + rng.exponential(1.0 / density[cols])
    ok = (t < t_out[rows, cols]) & (t < t_limit[rows])
    rows, cols, t = rows[ok], cols[ok], t[ok]
    order = np.argsort(-t)  # assign the nearest last so that it wins
    best_t[rows[order]] = t[order]
    best_k[rows[order]] = cols[order]
    return best_t, best_k
