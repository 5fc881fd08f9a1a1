#!/usr/bin/env python3
"""Before/after figures of the paper's failures for the navigation README (top views).

For each scenario world of andabata_bringup/test/worlds (puddle, overhang, bough, tall_grass)
two recorded missions: the paper's rules ("before": bench/paper_rules_mission.launch) and the
stack as it is ("now"). Record them (synchronous simulator, seed 1), then draw:

    T=$(rospack find andabata_bringup)/test; R=/tmp/failures
    for w in puddle:straight_25m overhang:straight_25m bough:straight_25m \\
             tall_grass:behind_grass; do
      rosrun andabata_bringup run_mission --world $T/worlds/${w%:*}.yaml \\
          --mission $T/missions/${w#*:}.yaml --seed 1 --rtf 0 --sync --keep-going \\
          --time-limit 300 --out $R/${w%:*}_now
      rosrun andabata_bringup run_mission ... --out $R/${w%:*}_paper \\
          --launch $(rospack find andabata_navigation)/bench/paper_rules_mission.launch
    done
    .venv/bin/python3 src/andabata_navigation/bench/figure_failures.py --reports $R \\
        --out-dir src/andabata_navigation/doc

writes doc/failure_<world>.png: the world from above (andabata_bringup's report drawing), the
true path of each run, where it touched something, and the outcome in the legend.
"""
import argparse
import json
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rospkg  # noqa: E402

from andabata_bringup.figures import _world_axes  # noqa: E402
from andabata_bringup.metrics import robot_footprints  # noqa: E402
from andabata_bringup.mission_log import MissionLog  # noqa: E402
from andabata_bringup.world_view import load_world_view, polygon_distances  # noqa: E402

SCENARIOS = ('puddle', 'overhang', 'bough', 'tall_grass')
RUNS = (('paper', "paper's rules (before)", '#d62728', '--'), ('now', 'now', '#1f4fd6', '-'))


def outcome(folder, truth, world):
    with open(os.path.join(folder, 'metrics.json')) as f:
        m = json.load(f)
    text = 'reached' if m['success'] else m['reason'].split(':')[0]
    if m['collisions']:
        text += ', %d contact%s' % (m['collisions'], 's' if m['collisions'] > 1 else '')
    feet = robot_footprints(truth)
    if any(polygon_distances(feet, o.polygon).min() == 0.0
           for o in world.obstacles if o.cls == 'puddle'):
        text += ', through the water'
    return text


def draw(world_file, reports, name, out):
    world = load_world_view(world_file)
    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    _world_axes(ax, world)
    for tag, label, colour, style in RUNS:
        folder = os.path.join(reports, '%s_%s' % (name, tag))
        log = MissionLog.load(os.path.join(folder, 'mission_log.npz'))
        t = log.truth
        ax.plot(t[:, 1], t[:, 2], style, color=colour, lw=1.6,
                label='%s: %s' % (label, outcome(folder, t, world)))
        for when, _what in log.collisions:
            k = min(np.searchsorted(t[:, 0], when), len(t) - 1)
            ax.plot(t[k, 1], t[k, 2], 'x', color=colour, ms=9, mew=2)
    (x0, y0), goal = log.truth[0, 1:3], np.asarray(log.waypoints)[-1]
    ax.add_patch(plt.Circle(goal, log.proximity_radius, fill=False, ec='green', lw=1.2))
    ax.plot(*goal, 'o', color='green', ms=5)
    ax.plot(x0, y0, 'x', color='black', ms=9, mew=2)
    ax.set_xlim(min(x0, goal[0]) - 2, max(x0, goal[0]) + 4)
    ax.set_ylim(-5, 5)
    ax.legend(loc='lower left', fontsize=7, framealpha=0.9)
    ax.set_title('%s: start (x), goal (green circle)' % name.replace('_', ' '), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--reports', required=True, help='folder of <world>_paper, <world>_now')
    ap.add_argument('--out-dir', required=True)
    ap.add_argument('--worlds', default=','.join(SCENARIOS))
    args = ap.parse_args()
    worlds = os.path.join(rospkg.RosPack().get_path('andabata_bringup'), 'test', 'worlds')
    for name in args.worlds.split(','):
        out = os.path.join(args.out_dir, 'failure_%s.png' % name)
        draw(os.path.join(worlds, name + '.yaml'), args.reports, name, out)
        print('figure_failures: wrote %s' % out, file=sys.stderr)


if __name__ == '__main__':
    main()
