"""The evaluation's results: one table (CSV) of every run and an HTML summary with plots."""
import html
import os

INPUT_COLUMNS = ('run_id', 'kind', 'world_seed', 'world_file', 'mission', 'noise_seed',
                 'launch_args', 'launch')


def table(rows):
    """A pandas DataFrame: the inputs first, then every metrics key, one row per run."""
    import pandas as pd
    frame = pd.DataFrame(rows)
    first = [c for c in INPUT_COLUMNS if c in frame.columns]
    frame = frame[first + sorted(c for c in frame.columns if c not in first)]
    return frame.sort_values('run_id').reset_index(drop=True)


def write_table(frame, path):
    tmp = path + '.tmp'
    frame.to_csv(tmp, index=False)
    os.replace(tmp, path)


def stats(frame):
    """Headline numbers: runs, successes, collisions, path-length ratio, clearance."""
    ran = frame[~frame['evaluation_failure'].astype(bool)] if len(frame) else frame
    ok = ran[ran['success'].astype(bool)] if len(ran) else ran
    col = ran['collisions'] if 'collisions' in ran else None
    ratio = ok['path_length_ratio'].dropna() if 'path_length_ratio' in ok else []
    clearance = ran['min_clearance_m'].dropna() if 'min_clearance_m' in ran else []
    return {
        'runs': int(len(frame)),
        'missions_run': int(len(ran)),
        'evaluation_failures': int(len(frame) - len(ran)),
        'success_rate': float(ok.shape[0] / len(ran)) if len(ran) else None,
        'collisions': int(col.fillna(0).sum()) if col is not None else 0,
        'path_length_ratio_median': float(ratio.median()) if len(ratio) else None,
        'min_clearance_m_median': float(clearance.median()) if len(clearance) else None,
    }


def _figures(frame, folder):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    figs = []

    def save(fig, name, caption):
        fig.tight_layout()
        fig.savefig(os.path.join(folder, name), dpi=80)
        plt.close(fig)
        figs.append((name, caption))

    seeds = frame['world_seed'].where(frame['world_seed'] >= 0, frame['run_id'])
    fig, ax = plt.subplots(figsize=(8, 3))
    ok = frame['success'].astype(bool)
    ax.bar(range(len(frame)), [1] * len(frame), color=['tab:green' if s else 'tab:red'
                                                       for s in ok])
    ax.set_xticks(range(len(frame)))
    ax.set_xticklabels(['%s %s' % (k, s) for k, s in zip(frame['kind'], seeds)], rotation=90,
                       fontsize=7)
    ax.set_yticks([])
    ax.set_title('success by world seed (green reached, red failed)')
    save(fig, 'success_by_seed.png', 'Success by seed')

    fig, ax = plt.subplots(figsize=(5, 3))
    ratio = frame.loc[ok, 'path_length_ratio'].dropna() if 'path_length_ratio' in frame else []
    ax.hist(ratio, bins=20, color='tab:blue')
    ax.set_xlabel('path length / straight line (successful runs)')
    ax.set_ylabel('runs')
    save(fig, 'path_length_ratio.png', 'Path-length ratio')

    fig, ax = plt.subplots(figsize=(6, 3))
    reasons = frame.loc[~ok, 'reason'].fillna('?').str.split(':').str[0].value_counts()
    ax.barh(reasons.index[::-1], reasons.values[::-1], color='tab:red')
    ax.set_xlabel('failed runs')
    ax.set_title('failures by reason')
    save(fig, 'failures_by_reason.png', 'Failures by reason')

    fig, ax = plt.subplots(figsize=(5, 3))
    clearance = frame['min_clearance_m'].dropna() if 'min_clearance_m' in frame else []
    ax.hist(clearance, bins=20, color='tab:orange')
    ax.set_xlabel('minimum clearance to a hazard [m]')
    ax.set_ylabel('runs')
    save(fig, 'clearance.png', 'Clearance distribution')
    return figs


def write_summary(frame, folder, title='Andabata evaluation'):
    """summary.html with the headline numbers, the four plots and a row per failed run."""
    os.makedirs(folder, exist_ok=True)
    numbers = stats(frame)
    figs = _figures(frame, folder) if len(frame) else []
    failed = frame[~frame['success'].astype(bool)] if len(frame) else frame
    lines = ['<html><head><meta charset="utf-8"><title>%s</title></head><body>'
             % html.escape(title), '<h1>%s</h1>' % html.escape(title), '<table>']
    lines += ['<tr><td>%s</td><td>%s</td></tr>' % (k, html.escape(str(v)))
              for k, v in numbers.items()]
    lines.append('</table>')
    lines += ['<h2>%s</h2><img src="%s">' % (c, n) for n, c in figs]
    lines.append('<h2>Failed runs</h2><table><tr><th>run</th><th>reason</th></tr>')
    lines += ['<tr><td><a href="runs/%s/report.html">%s</a></td><td>%s</td></tr>'
              % (r, r, html.escape(str(reason)))
              for r, reason in zip(failed['run_id'], failed['reason'])]
    lines.append('</table></body></html>')
    with open(os.path.join(folder, 'summary.html'), 'w') as f:
        f.write('\n'.join(lines))
    return numbers
