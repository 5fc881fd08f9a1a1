import os

import pandas as pd

from andabata_evaluate import summary
from andabata_evaluate.grid import Run
from andabata_evaluate.runner import failure_row, flatten


def rows():
    out = []
    for seed, ok in ((1, True), (2, False), (3, True)):
        r = Run(kind='natural', world_seed=seed).inputs()
        r.update(flatten({'success': ok, 'reason': 'all_reached' if ok else 'stuck: 0.1 m',
                          'collisions': 0 if ok else 1, 'path_length_ratio': 1.1 * seed,
                          'min_clearance_m': 0.4, 'latency_ms': {'map': {'median': 18}}}),
                 evaluation_failure=False)
        out.append(r)
    out.append(failure_row(Run(world_file='/w/bough.yaml'), 'worker died'))
    return out


def test_table_has_inputs_first_and_every_metric(tmp_path):
    frame = summary.table(rows())
    assert list(frame.columns[:3]) == ['run_id', 'kind', 'world_seed']
    assert 'latency_ms.map.median' in frame.columns
    path = str(tmp_path / 'results.csv')
    summary.write_table(frame, path)
    back = pd.read_csv(path)
    assert len(back) == 4 and set(frame.columns) == set(back.columns)


def test_stats_leave_evaluation_failures_out_of_the_rates():
    numbers = summary.stats(summary.table(rows()))
    assert numbers['runs'] == 4
    assert numbers['missions_run'] == 3
    assert numbers['evaluation_failures'] == 1
    assert numbers['success_rate'] == 2 / 3
    assert numbers['collisions'] == 1
    assert numbers['path_length_ratio_median'] == 1.1 * 2


def test_summary_html_has_the_four_plots(tmp_path):
    summary.write_summary(summary.table(rows()), str(tmp_path))
    text = (tmp_path / 'summary.html').read_text()
    for png in ('success_by_seed.png', 'path_length_ratio.png', 'failures_by_reason.png',
                'clearance.png'):
        assert png in text and os.path.getsize(str(tmp_path / png)) > 1000
    assert 'worker died' in text and 'runs/natural_002_n0/report.html' in text
