"""Figure of the navigation README: centre lines against footprint lines at a post wall.

    .venv/bin/python3 src/andabata_navigation/bench/figure_footprint.py --out doc/footprint.png

A wall of posts 2 m ahead with one gap 0.15 m wider than Andabata's footprint (0.66 m, from
the URDF), the goal straight ahead. Left: the paper's cells and its 32 centre lines; a centre
line whose corridor (footprint half width + padding) is clear would be the only way through,
and none is. Right: the 512 candidate lines of the footprint rule; the admissible ones (green)
pass the gap, the chosen one is drawn thick.
"""
import argparse
import math
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'src'))

from andabata_navigation.direction import (DirectionChooser, DirectionParams,  # noqa: E402
                                           blocked_lines, sector_centres)
from andabata_navigation.footprint import footprint_from_urdf, half_width  # noqa: E402
from andabata_navigation.labels import POINT_NONTRAVERSABLE, POINT_TRAVERSABLE  # noqa: E402
from andabata_navigation.polar_map import PolarMapBuilder, paper_radii  # noqa: E402


def scene(half):
    """Ground points on a grid, post surfaces (points 0.1-1.2 m up), the gap's centre y."""
    gap, r, y0 = 2 * half + 0.15, 0.1, 0.3
    centres = [(2.0, y0 + s * (gap / 2 + r + k * 0.35)) for s in (-1, 1) for k in range(9)]
    g = np.mgrid[-4:4:0.1, -4:4:0.1].reshape(2, -1).T
    ground = np.column_stack([g, np.zeros(len(g))])
    a = np.linspace(0, 2 * math.pi, 24, endpoint=False)
    posts = np.concatenate([np.column_stack([x + r * np.cos(a), y + r * np.sin(a),
                                             np.full(a.size, z)])
                            for x, y in centres for z in (0.1, 0.6, 1.2)])
    pts = np.concatenate([ground, posts])
    labels = np.array([POINT_TRAVERSABLE] * len(ground) + [POINT_NONTRAVERSABLE] * len(posts),
                      dtype=np.uint32)
    return pts, labels, centres, r, y0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--out', required=True)
    args = ap.parse_args()
    with open(os.path.join(HERE, '..', 'config', 'navigation.yaml')) as f:
        c = yaml.safe_load(f)['reactive_navigator']
    with open(os.path.join(HERE, '..', '..', 'andabata_description', 'urdf', 'andabata.urdf')) as f:
        half = half_width(footprint_from_urdf(f.read()))
    width = half + c['footprint_padding']
    radii = paper_radii(c['tau'], c['num_radii'], c['max_radius'])
    builder = PolarMapBuilder(radii, c['num_sectors'], c['nontraversable_fraction'],
                              c['traversable_fraction'], c['overhang_height'],
                              c['step_height'], c['clearance_reach'])
    pts, labels, centres, r, y0 = scene(half)
    grid = builder.build(pts, labels, (0.0, 0.0, 0.0))
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.3))
    for ax, k, title in ((axes[0], 1, 'paper: 32 centre lines'),
                         (axes[1], c['lines_per_sector'],
                          'footprint rule: %d lines per sector' % c['lines_per_sector'])):
        for (x, y) in centres:
            ax.add_patch(plt.Circle((x, y), r, color='saddlebrown'))
        if k == 1:
            for s in range(grid.num_sectors):
                for a in range(3):
                    if grid.labels[s, a] == 2:
                        th = np.linspace(s, s + 1, 8) * grid.sector_width
                        ring = np.concatenate([np.full(8, radii[a]), np.full(8, radii[a + 1])])
                        th = np.concatenate([th, th[::-1]])
                        xs, ys = ring * np.cos(th), ring * np.sin(th)
                        ax.fill(xs, ys, color='red', alpha=0.3, lw=0)
        lines = sector_centres(grid.num_sectors * k)
        free = ~blocked_lines(grid.obstacles, lines.size, width, c['clearance_reach'])
        ahead = np.abs(lines) < math.radians(50)
        for ang, ok in zip(lines[ahead], free[ahead]):
            ax.plot([0, 3 * math.cos(ang)], [0, 3 * math.sin(ang)],
                    color='green' if ok else 'lightgrey', lw=0.8)
        chooser = DirectionChooser(DirectionParams(c['k1'], c['k2'], c['k3'], c['k4'], width,
                                                   c['clearance_reach'], k))
        choice = chooser.choose(grid.labels, 0.0, 0.0, 0.0, grid.ground, grid.obstacles)
        if choice.valid and abs(choice.direction) < math.radians(50):
            ax.plot([0, 3 * math.cos(choice.direction)], [0, 3 * math.sin(choice.direction)],
                    color='blue', lw=2.5)
        ax.add_patch(plt.Rectangle((-0.335, -half), 0.67, 2 * half, fill=False, color='k'))
        ax.annotate("gap %.2f m" % (2 * half + 0.15), (2.15, y0 - 0.12), fontsize=8)
        ax.set_title('%s: %s' % (title, 'through the gap' if choice.valid and
                                 abs(2 * math.tan(choice.direction) - y0) < 0.4 else
                                 'no line through the gap'), fontsize=9)
        ax.set_xlim(-0.6, 3.2)
        ax.set_ylim(-1.9, 1.9)
        ax.set_aspect('equal')
        ax.set_xlabel('x [m]')
    axes[0].set_ylabel('y [m]')
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=70)


if __name__ == '__main__':
    main()
