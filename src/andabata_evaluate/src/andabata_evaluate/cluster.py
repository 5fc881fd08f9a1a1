"""Runs a grid on Dask distributed: a LocalCluster by default, or an existing scheduler.

One run per worker process (1 thread each), each run_mission on its own master. A worker that
dies while running a run (the nanny restarts it) has its run rescheduled once; a second death
makes Dask give up on it (KilledWorker) and the run is recorded failed with that reason.
"""
import os
import uuid

from andabata_evaluate.runner import execute_run, is_finished, read_row, record_failure

# Dask's name for "times a task may be on a worker that dies"; 1 = retried once.
ALLOWED_FAILURES = 1


class SchedulerUnreachable(RuntimeError):
    pass


def default_workers():
    """One worker per core (a mission's processes need about half a core at rtf 1)."""
    return max(1, len(os.sched_getaffinity(0)))


def connect(scheduler=None, workers=None, timeout=10.0):
    """A dask.distributed Client; raises SchedulerUnreachable naming the address."""
    import dask
    from distributed import Client, LocalCluster
    dask.config.set({'distributed.scheduler.allowed-failures': ALLOWED_FAILURES})
    if scheduler:
        try:
            return Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError) as err:
            raise SchedulerUnreachable('cannot reach the Dask scheduler at %s within %.0f s: %s'
                                       % (scheduler, timeout, err)) from None
    cluster = LocalCluster(n_workers=workers or default_workers(), threads_per_worker=1,
                           processes=True, dashboard_address=':0', memory_limit=0)
    return Client(cluster)


def close(client):
    cluster = client.cluster
    client.close()
    if cluster is not None:
        cluster.close()


def evaluate(client, runs, out, execute=execute_run, progress=True, **kwargs):
    """Rows of every run of the grid: finished ones read back, the others run on the cluster.
    An interrupt cancels what is left; every run finished until then is kept on disk."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker
    from tqdm import tqdm
    rows = [read_row(out, r) for r in runs if is_finished(out, r)]
    todo = [r for r in runs if not is_finished(out, r)]
    # A fresh key each time: a key of an earlier call may still be on its way out.
    futures = {client.submit(execute, r, out, key='run-%s-%s' % (r.run_id, uuid.uuid4().hex[:8]),
                             **kwargs): r for r in todo}
    bar = tqdm(total=len(runs), initial=len(rows), unit='run', disable=not progress,
               desc='missions')
    try:
        for future in as_completed(futures):
            run = futures[future]
            try:
                row = future.result()
            except KilledWorker:
                row = record_failure(out, run, 'worker died (run retried once, died again)')
            except Exception as err:   # noqa: B902  a bug in a run must not end the others
                row = record_failure(out, run, 'evaluation error: %s: %s'
                                     % (type(err).__name__, err))
            rows.append(row)
            bar.set_postfix_str('%s %s' % (run.run_id, 'ok' if row.get('success') else 'failed'))
            bar.update()
    finally:
        bar.close()
        client.cancel([f for f in futures if not f.done()])
    return rows
