"""The runner on a real Dask LocalCluster (2 worker processes): retries, failures, resume."""
import json
import os
import socket
import subprocess
import sys

import pytest

import cluster_tasks
from andabata_evaluate import cluster
from andabata_evaluate.grid import make_grid
from andabata_evaluate.runner import run_dir

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), 'scripts', 'andabata_evaluate')


@pytest.fixture()
def client():
    c = cluster.connect(workers=2)
    yield c
    cluster.close(c)


def attempts(out, run):
    with open(os.path.join(out, 'attempts', run.run_id)) as f:
        return [int(line) for line in f]


def test_a_dead_worker_s_run_is_retried_once(client, tmp_path):
    out = str(tmp_path)
    runs = make_grid(kinds=['natural'], seeds=[1, 2])
    rows = {r['run_id']: r for r in cluster.evaluate(client, runs, out, progress=False,
                                                     execute=cluster_tasks.die_on_first_attempt)}
    assert all(r['success'] for r in rows.values())
    pids = attempts(out, runs[0])
    assert len(pids) == 2 and rows[runs[0].run_id]['worker'] != pids[0]


def test_a_run_that_kills_its_worker_twice_is_recorded_failed(client, tmp_path):
    out = str(tmp_path)
    run, = make_grid(kinds=['clutter'], seeds=[5])
    row, = cluster.evaluate(client, [run], out, progress=False, execute=cluster_tasks.always_die)
    assert not row['success'] and row['evaluation_failure']
    assert 'worker died' in row['reason']
    assert len(attempts(out, run)) == 2
    with open(os.path.join(out, 'failures', run.run_id + '.json')) as f:
        assert json.load(f)['reason'] == row['reason']


def test_an_error_in_a_run_fails_that_run_only(client, tmp_path):
    runs = make_grid(kinds=['natural'], seeds=[1, 2])
    rows = cluster.evaluate(client, runs, str(tmp_path), progress=False,
                            execute=cluster_tasks.raise_error)
    assert sorted(r['reason'] for r in rows) == [
        'evaluation error: RuntimeError: broken world 1',
        'evaluation error: RuntimeError: broken world 2']


def test_finished_runs_are_skipped(client, tmp_path):
    out = str(tmp_path)
    runs = make_grid(kinds=['natural'], seeds=[1, 2, 3])
    os.makedirs(run_dir(out, runs[1]))
    with open(os.path.join(run_dir(out, runs[1]), 'metrics.json'), 'w') as f:
        json.dump({'success': True, 'reason': 'all_reached', 'collisions': 0}, f)
    rows = cluster.evaluate(client, runs, out, progress=False,
                            execute=cluster_tasks.count_calls)
    assert sorted(os.listdir(os.path.join(out, 'attempts'))) == [runs[0].run_id,
                                                                  runs[2].run_id]
    finished = [r for r in rows if r['run_id'] == runs[1].run_id]
    assert finished[0]['success'] and finished[0]['kind'] == 'natural'


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_exits_2_before_any_run(tmp_path):
    out = tmp_path / 'eval'
    res = subprocess.run([sys.executable, SCRIPT, '--kind', 'natural', '--seeds', '1',
                          '--scheduler', 'tcp://127.0.0.1:%d' % free_port(), '--out', str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=120)
    assert res.returncode == 2, res.stderr
    assert 'cannot reach the Dask scheduler at tcp://127.0.0.1:' in res.stderr
    assert not out.exists()


def test_bad_grid_exits_2(tmp_path):
    res = subprocess.run([sys.executable, SCRIPT, '--kind', 'swamp', '--seeds', '1', '--out',
                          str(tmp_path / 'eval')], stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=60)
    assert res.returncode == 2 and 'unknown world kind' in res.stderr
