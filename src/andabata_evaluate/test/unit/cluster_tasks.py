"""Task functions the Dask workers of test_cluster.py import (by name, from PYTHONPATH)."""
import os

from andabata_evaluate.runner import failure_row


def _attempt(run, out):
    folder = os.path.join(out, 'attempts')
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, run.run_id), 'a') as f:
        f.write('%d\n' % os.getpid())
    with open(os.path.join(folder, run.run_id)) as f:
        return len(f.readlines())


def die_on_first_attempt(run, out, **kwargs):
    """The worker process dies (as on an OOM kill) the first time it runs this run."""
    if run.world_seed == 1 and _attempt(run, out) == 1:
        os._exit(9)
    return dict(run.inputs(), success=True, reason='all_reached', worker=os.getpid())


def always_die(run, out, **kwargs):
    _attempt(run, out)
    os._exit(9)


def raise_error(run, out, **kwargs):
    raise RuntimeError('broken world %d' % run.world_seed)


def count_calls(run, out, **kwargs):
    _attempt(run, out)
    return failure_row(run, 'counted')
