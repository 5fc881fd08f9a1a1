"""Straightforward numpy/scipy implementation of the C++ kNN features (cKDTree + batched
eigh): the baseline of the benchmark and a cross-check of the C++ core in the tests."""
import numpy as np
from scipy.ndimage import maximum_filter, minimum_filter
from scipy.spatial import cKDTree

NAMES = ['scatterness', 'linearness', 'surfaceness', 'normal_verticality', 'line_verticality',
         'height_range', 'height_above_min', 'relative_height', 'height_above_sensor',
         'context_height_above_min', 'context_height_range']


def context_features(xyz, pts, centre, max_range, context_radius, context_cell):
    """z - lowest z and highest z below the scan centre (or z) - lowest z, over the square of
    grid cells within context_radius of each point of xyz; pts are all finite points."""
    reach = max(1, int(round(context_radius / context_cell)))
    half = max_range + context_radius
    size = int(np.ceil(2.0 * half / context_cell))
    origin = np.asarray(centre[:2], np.float64) - half

    def cells(p):
        rc = np.floor((p[:, [1, 0]] - origin[[1, 0]]) / context_cell).astype(int)
        return rc, ((rc >= 0) & (rc < size)).all(axis=1)

    low = np.full((size, size), np.inf)
    high = np.full((size, size), -np.inf)
    rc, inside = cells(pts)
    np.minimum.at(low, (rc[inside, 0], rc[inside, 1]), pts[inside, 2])
    below = inside & (pts[:, 2] < centre[2])
    np.maximum.at(high, (rc[below, 0], rc[below, 1]), pts[below, 2])
    low = minimum_filter(low, size=2 * reach + 1, mode='constant', cval=np.inf)
    high = maximum_filter(high, size=2 * reach + 1, mode='constant', cval=-np.inf)
    rc, _ = cells(xyz)  # points within max_range: always on the grid
    lowest, highest = low[rc[:, 0], rc[:, 1]], high[rc[:, 0], rc[:, 1]]
    z = xyz[:, 2]
    return z - lowest, np.maximum(highest, z) - lowest


def compute_features(xyz, centre, neighbours=5, search_radius=0.5, max_range=12.0, context_radius=1.0,
                     context_cell=0.25):
    """(index of the points within max_range, features N x len(NAMES), valid N) as the C++ core."""
    xyz = np.asarray(xyz, dtype=np.float64)
    finite = np.isfinite(xyz).all(axis=1)
    index = np.flatnonzero(finite & (np.sum((xyz - centre) ** 2, axis=1) < max_range ** 2))
    pts = xyz[finite]
    tree = cKDTree(pts)
    dist, nn = tree.query(xyz[index], k=neighbours + 1, distance_upper_bound=search_radius)
    # Column 0 is the point itself; a neighbour beyond the radius comes back as inf.
    valid = np.isfinite(dist[:, neighbours])
    feats = np.zeros((index.shape[0], len(NAMES)), np.float32)
    if not valid.any():
        return index, feats, valid
    hood = pts[nn[valid]]  # M x (k + 1) x 3
    centred = hood - hood.mean(axis=1, keepdims=True)
    cov = np.einsum('mki,mkj->mij', centred, centred) / hood.shape[1]
    w, v = np.linalg.eigh(cov)  # ascending
    w = np.maximum(w, 0.0)
    l3, l2, l1 = w[:, 0], w[:, 1], w[:, 2]
    safe = np.where(l1 > 1e-12, l1, 1.0)
    z = hood[:, :, 2]
    zmin, zmax = z.min(axis=1), z.max(axis=1)
    rng = zmax - zmin
    out = np.stack([
        np.where(l1 > 1e-12, l3 / safe, 0.0),
        np.where(l1 > 1e-12, (l1 - l2) / safe, 0.0),
        np.where(l1 > 1e-12, (l2 - l3) / safe, 0.0),
        np.abs(v[:, 2, 0]),
        np.abs(v[:, 2, 2]),
        rng,
        z[:, 0] - zmin,
        np.where(rng > 1e-3, (z[:, 0] - zmin) / np.where(rng > 1e-3, rng, 1.0), 0.0),
        z.mean(axis=1) - centre[2],
        *context_features(xyz[index[valid]], pts, centre, max_range, context_radius, context_cell),
    ], axis=1)
    feats[valid] = out
    return index, feats, valid
