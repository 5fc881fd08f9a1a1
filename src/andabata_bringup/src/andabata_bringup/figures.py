"""The report's figures, after the paper's figures 7-11 (matplotlib, Agg backend, no display)."""
import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LightSource  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from andabata_msgs.msg import PointLabel  # noqa: E402
from andabata_navigation.views import POINT_COLOURS, PolarMapView  # noqa: E402

OBSTACLE_COLORS = {'rock': '#7f7f7f', 'tree': '#2e6b2e', 'trunk': '#6b4a2e', 'grass': '#b5c93a',
                   'fence': '#8b5a2b', 'barrier': '#d62728', 'puddle': '#6fa8dc',
                   'ditch': '#3b2f2f', 'box': '#9467bd', 'cylinder': '#8c564b'}
# the headless views' colours (andabata_navigation.views), as matplotlib takes them
POINT_COLORS = {label: tuple(c / 255.0 for c in POINT_COLOURS[label])
                for label in (PointLabel.TRAVERSABLE, PointLabel.NONTRAVERSABLE,
                              PointLabel.INDEFINITE)}
MAP_PIXELS = 500   # [px] each map of figure 11


def _world_axes(ax, world, fig=None):
    xmin, xmax, ymin, ymax = world.extent
    if world.heights is not None:
        shade = LightSource(azdeg=315, altdeg=45).hillshade(world.heights, vert_exag=3)
        img = ax.imshow(world.heights, origin='lower', extent=world.extent, cmap='YlOrBr',
                        alpha=0.7)
        ax.imshow(shade, origin='lower', extent=world.extent, cmap='gray', alpha=0.35)
        if fig is not None:
            fig.colorbar(img, ax=ax, shrink=0.7, label='terrain height [m]')
    classes = sorted({o.cls for o in world.obstacles})
    for cls in classes:
        ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, fc=OBSTACLE_COLORS.get(cls, 'black'),
                             ec='black', lw=0.4, label=cls))
    for obstacle in world.obstacles:
        color = OBSTACLE_COLORS.get(obstacle.cls, 'black')
        if obstacle.canopy is not None:
            ax.add_patch(Polygon(obstacle.canopy, closed=True, fc='#2e6b2e', alpha=0.25, ec='none'))
        ax.add_patch(Polygon(obstacle.polygon, closed=True, fc=color, ec='black', lw=0.4,
                             alpha=0.9))
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect('equal')
    ax.set_xlabel('east [m]')
    ax.set_ylabel('north [m]')


def _waypoints(ax, log):
    for i, (e, n) in enumerate(np.asarray(log.waypoints)):
        ax.add_patch(Circle((e, n), log.proximity_radius, fill=False, ec='green', lw=1.5))
        ax.plot(e, n, 'o', color='green', ms=5)
        ax.annotate('%d' % (i + 1), (e, n), xytext=(4, 4), textcoords='offset points',
                    color='darkgreen', fontsize=9)


def trajectory(path, log, world, truth):
    """Figure 7: true path (blue), GPS fixes (red dots), waypoints, start (black X)."""
    fig, ax = plt.subplots(figsize=(8, 7))
    _world_axes(ax, world, fig)
    if len(log.gps):
        ax.plot(log.gps[:, 1], log.gps[:, 2], '.', color='red', ms=2.5, label='GPS')
    if len(truth):
        ax.plot(truth[:, 1], truth[:, 2], '-', color='blue', lw=1.5, label='true path')
    _waypoints(ax, log)
    start = log.start or (tuple(truth[0, 1:3]) if len(truth) else None)
    if start is not None:
        ax.plot(start[0], start[1], 'x', color='black', ms=10, mew=2.5, label='start')
    ax.legend(loc='upper left', bbox_to_anchor=(1.25, 1.0), fontsize=8)
    ax.set_title('Path followed (figure 7)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def time_step(duration, marks=10):
    """A round time-stamp spacing [s] giving at most about `marks` stamps."""
    for step in (5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0):
        if duration / step <= marks:
            return step
    return 1200.0


def trajectory_time(path, log, truth, every=None):
    """Figure 8: the path in horizontal coordinates with time stamps every `every` s."""
    fig, ax = plt.subplots(figsize=(7, 6))
    if len(truth):
        t = truth[:, 0] - truth[0, 0]
        every = every or time_step(t[-1])
        sc = ax.scatter(truth[:, 1], truth[:, 2], c=t, s=2, cmap='viridis')
        fig.colorbar(sc, ax=ax, label='time [s]')
        for mark in np.arange(0.0, t[-1] + 1e-9, every):
            i = int(np.searchsorted(t, mark))
            i = min(i, len(t) - 1)
            ax.plot(truth[i, 1], truth[i, 2], 'k.', ms=6)
            ax.annotate('%.0f s' % mark, (truth[i, 1], truth[i, 2]), xytext=(5, -10),
                        textcoords='offset points', fontsize=8)
    _waypoints(ax, log)
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('east [m]')
    ax.set_ylabel('north [m]')
    ax.grid(True, lw=0.3)
    ax.set_title('Trajectory with time stamps (figure 8)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def elevation_heading(path, truth, waypoint_times=()):
    """Figure 9: elevation and heading (compass convention: ccw from east, degrees)."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    if len(truth):
        t = truth[:, 0] - truth[0, 0]
        ax1.plot(t, truth[:, 3], color='saddlebrown')
        ax2.plot(t, np.degrees(truth[:, 6]), '.', color='navy', ms=1.5)
        for wt in waypoint_times:
            for ax in (ax1, ax2):
                ax.axvline(wt - truth[0, 0], color='green', lw=0.8, ls='--')
    ax1.set_ylabel('elevation [m]')
    ax2.set_ylabel('heading [deg]')
    ax2.set_ylim(-180, 180)
    ax2.set_yticks([-180, -90, 0, 90, 180])
    ax2.set_xlabel('time [s]')
    for ax in (ax1, ax2):
        ax.grid(True, lw=0.3)
    ax1.set_title('Elevation and heading (figure 9)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def classified_scan(path, cloud, center=None, max_range=None):
    """Figure 10: top view of one classified 3D scan (x y z label rows)."""
    fig, ax = plt.subplots(figsize=(7, 7))
    cloud = np.asarray(cloud) if cloud is not None else np.zeros((0, 4))
    for label, color in POINT_COLORS.items():
        sel = cloud[:, 3] == label
        name = {PointLabel.TRAVERSABLE: 'traversable', PointLabel.NONTRAVERSABLE: 'nontraversable',
                PointLabel.INDEFINITE: 'indefinite'}[label]
        ax.scatter(cloud[sel, 0], cloud[sel, 1], s=0.3, color=color,
                   label='%s (%d)' % (name, int(sel.sum())), rasterized=True)
    if center is not None:
        ax.plot(center[0], center[1], 'k^', ms=8)
        if max_range:
            ax.set_xlim(center[0] - max_range, center[0] + max_range)
            ax.set_ylim(center[1] - max_range, center[1] + max_range)
    ax.set_aspect('equal')
    ax.set_xlabel('east [m]')
    ax.set_ylabel('north [m]')
    ax.legend(loc='upper right', markerscale=15, fontsize=8)
    ax.set_title('Classified 3D scan, %d points (figure 10)' % len(cloud))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _polar_map(ax, m):
    """One map as view_node draws it (views/polar_map): the same pixels in the report."""
    img = PolarMapView(MAP_PIXELS, m.radii, m.labels.shape[0]).draw(
        m.labels, m.direction if m.valid else float('nan'), m.goal_direction, m.heading)
    ax.imshow(img, interpolation='nearest')
    ax.set_axis_off()
    state = '' if m.valid else ' (no admissible sector)'
    ax.set_title('scan %d, map %d%s' % (m.scan_id, m.map_index + 1, state), fontsize=9)


def polar_maps(path, maps):
    """Figure 11: the consecutive maps of one scan, chosen direction (magenta), goal, heading."""
    maps = list(maps)[:3]
    fig, axes = plt.subplots(1, max(len(maps), 1), figsize=(4.2 * max(len(maps), 1), 4.6))
    axes = np.atleast_1d(axes)
    for ax, m in zip(axes, maps):
        _polar_map(ax, m)
    if not maps:
        axes[0].text(0.5, 0.5, 'no traversability map', ha='center', transform=axes[0].transAxes)
        axes[0].set_axis_off()
    fig.suptitle('Traversability maps of one 3D scan (figure 11); north up, east right')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
