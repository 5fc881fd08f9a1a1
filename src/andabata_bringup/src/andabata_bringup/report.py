"""Writes a mission's report folder: metrics.json, the five figures and report.html.

    python3 -m andabata_bringup.report DIR [--world WORLD.yaml]

redraws the report of DIR from its mission_log.npz (no ROS needed).
"""
import argparse
import html
import json
import os
import sys

import numpy as np

from andabata_bringup import figures
from andabata_bringup.metrics import PAPER, compute_metrics, json_safe, mission_window
from andabata_bringup.mission_log import MissionLog
from andabata_bringup.world_view import WorldView

FIGURES = (('trajectory.png', 'Path followed: true path (blue), GPS fixes (red), waypoints with '
            'their proximity circles (green), start (black X). Paper: figure 7.'),
           ('trajectory_time.png', 'Trajectory with time stamps. Paper: figure 8.'),
           ('elevation_heading.png', 'Elevation and heading; dashed lines: waypoint reached. '
            'Paper: figure 9.'),
           ('classified_scan.png', 'One classified 3D scan from above: traversable green, '
            'nontraversable red, indefinite blue. Paper: figure 10.'),
           ('polar_maps.png', 'The three consecutive traversability maps of that scan with the '
            'chosen direction (magenta), goal (blue) and heading (black). Paper: figure 11.'))


def pick_scan(log, world):
    """Stamp of the scan to show in figures 10-11, and its maps.

    Prefers a scan with a stored cloud and three maps, taken closest to a ditch (as in the
    paper), otherwise the one whose maps hold the most nontraversable cells.
    """
    by_scan = {}
    for m in log.maps:
        by_scan.setdefault(m.scan_id, []).append(m)
    candidates = []
    for scan_id, maps in by_scan.items():
        maps = sorted(maps, key=lambda m: m.map_index)
        stamp = maps[0].scan_stamp
        has_cloud = any(abs(stamp - s) < 1e-6 for s in log.clouds)
        red = sum(int(np.sum(m.labels == 2)) for m in maps)
        centre = np.asarray(maps[0].center, dtype=float)
        ditch = min([np.min(np.linalg.norm(d.polygon - centre, axis=1))
                     for d in world.ditches()] or [np.inf])
        candidates.append(((not has_cloud, -min(len(maps), 3), ditch, -red), stamp, maps))
    if not candidates:
        stamp = next(iter(log.clouds), None) if log.clouds else None
        return stamp, []
    candidates.sort(key=lambda c: c[0])
    return candidates[0][1], candidates[0][2]


def _cloud_for(log, stamp):
    for s, cloud in log.clouds.items():
        if stamp is not None and abs(s - stamp) < 1e-6:
            return cloud
    return None


def _fmt(value, digits=1):
    if value is None:
        return '-'
    if isinstance(value, bool):
        return 'yes' if value else 'no'
    if isinstance(value, float):
        return ('%.' + str(digits) + 'f') % value if np.isfinite(value) else '-'
    if isinstance(value, int):
        return '{:,}'.format(value)
    return html.escape(str(value))


def render_html(metrics):
    rows = [('success', metrics['success'], None),
            ('reason', metrics['reason'], None),
            ('waypoints reached', '%d / %d' % (metrics['waypoints_reached'],
                                               metrics['waypoints_total']), '3 / 3'),
            ('path length [m]', metrics['path_length_m'], PAPER['path_length_m']),
            ('path length / straight line', metrics['path_length_ratio'], None),
            ('duration (sim) [s]', metrics['duration_s'], PAPER['duration_s']),
            ('3D scans', metrics['scans'], PAPER['scans']),
            ('points per scan (mean)', metrics['points_per_scan_mean'],
             PAPER['points_per_scan_mean']),
            ('traversability maps', metrics['maps'], PAPER['maps']),
            ('height climbed + descended [m]', metrics['climb_m'], PAPER['climb_m']),
            ('collisions', metrics['collisions'], 0),
            ('time in ditches [s]', metrics['ditch_time_s'], 0.0),
            ('min clearance to hazards [m]', metrics['min_clearance_m'], None),
            ('closest hazard class', metrics['min_clearance_class'], None),
            ('real-time factor', metrics['rtf'], 1.0)]
    body = ['<tr><th>metric</th><th>this run</th><th>paper (simulated run)</th></tr>']
    for name, ours, paper in rows:
        digits = 2 if 'clearance' in name or 'ratio' in name or 'factor' in name else 1
        if name == 'points per scan (mean)':
            ours, paper = int(round(ours)), ('~' + _fmt(paper))
        body.append('<tr><td>%s</td><td>%s</td><td>%s</td></tr>' % (
            name, _fmt(ours, digits), paper if isinstance(paper, str) else _fmt(paper, digits)))
    lat = ['<tr><th>stage</th><th>median [ms]</th><th>p95 [ms]</th><th>scans</th></tr>']
    for stage, v in metrics['latency_ms'].items():
        lat.append('<tr><td>%s</td><td>%.1f</td><td>%.1f</td><td>%d</td></tr>' % (
            stage, v['median'], v['p95'], v['n']))
    figs = ''.join('<figure><img src="%s" style="max-width:100%%"><figcaption>%s</figcaption>'
                   '</figure>\n' % (name, html.escape(caption)) for name, caption in FIGURES)
    title = 'Andabata mission %s in %s' % (html.escape(str(metrics.get('mission') or '')),
                                           html.escape(str(metrics.get('world') or '')))
    return ('<!DOCTYPE html>\n<html><head><meta charset="utf-8"><title>%s</title><style>'
            'body{font-family:sans-serif;max-width:900px;margin:auto}table{border-collapse:'
            'collapse}td,th{border:1px solid #999;padding:3px 8px;text-align:right}'
            'td:first-child{text-align:left}</style></head><body>\n<h1>%s</h1>\n'
            '<p>Seed %s. The paper: Martínez et al., reactive navigation of Andabata by '
            'continuous classification of ground traversability, section 5. Latencies are '
            'wall-clock times between the arrivals of the same 3D scan on consecutive topics.'
            '</p>\n<table>%s</table>\n<h2>Latency per stage</h2>\n<table>%s</table>\n'
            '<h2>Figures</h2>\n%s<p>All numbers: <a href="metrics.json">metrics.json</a>.</p>'
            '</body></html>\n') % (title, title, _fmt(metrics.get('seed')), ''.join(body),
                                   ''.join(lat), figs)


def write_report(out_dir, log, world):
    """Writes metrics.json, the figures and report.html into out_dir; returns the metrics."""
    os.makedirs(out_dir, exist_ok=True)
    metrics = compute_metrics(log, world)
    with open(os.path.join(out_dir, 'metrics.json'), 'w') as f:
        json.dump(json_safe(metrics), f, indent=2, sort_keys=True)
    truth = mission_window(log)
    figures.trajectory(os.path.join(out_dir, 'trajectory.png'), log, world, truth)
    figures.trajectory_time(os.path.join(out_dir, 'trajectory_time.png'), log, truth)
    figures.elevation_heading(os.path.join(out_dir, 'elevation_heading.png'), truth,
                              log.waypoint_times)
    stamp, maps = pick_scan(log, world)
    centre = maps[0].center if maps else None
    figures.classified_scan(os.path.join(out_dir, 'classified_scan.png'), _cloud_for(log, stamp),
                            centre, max_range=12.0)
    figures.polar_maps(os.path.join(out_dir, 'polar_maps.png'), maps)
    with open(os.path.join(out_dir, 'report.html'), 'w') as f:
        f.write(render_html(metrics))
    return metrics


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('dir', help='report folder holding mission_log.npz')
    parser.add_argument('--world', help='world file (default: the one named in the log)')
    args = parser.parse_args(argv)
    path = os.path.join(args.dir, 'mission_log.npz')
    if not os.path.isfile(path):
        print('report: no mission log %s' % path, file=sys.stderr)
        return 2
    log = MissionLog.load(path)
    world_file = args.world or log.world_name
    if world_file and os.path.isfile(world_file):
        from andabata_bringup.world_view import load_world_view
        world = load_world_view(world_file)
    else:
        world = WorldView(extent=_extent_of(log))
    write_report(args.dir, log, world)
    print('report: %s' % os.path.join(args.dir, 'report.html'))
    return 0


def _extent_of(log):
    pts = np.vstack([np.asarray(log.truth)[:, 1:3].reshape(-1, 2),
                     np.asarray(log.waypoints).reshape(-1, 2)])
    if not len(pts):
        return (-25.0, 25.0, -25.0, 25.0)
    lo, hi = pts.min(axis=0) - 5, pts.max(axis=0) + 5
    return (lo[0], hi[0], lo[1], hi[1])


if __name__ == '__main__':
    sys.exit(main())
