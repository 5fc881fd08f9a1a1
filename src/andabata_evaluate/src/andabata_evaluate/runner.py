"""One run of the grid: its world, its mission, one `run_mission` subprocess, its table row.

Folders under the evaluation's output folder:
  worlds/KIND_SEED.yaml         generated worlds (written atomically: runs may share one)
  missions/WORLD.yaml           `auto` missions
  runs/RUN_ID/                  a finished run: run_mission's report + inputs.json
  runs/.partial/RUN_ID.PID/     a run in progress; renamed to runs/RUN_ID when it finished
  failures/RUN_ID.json          a run that left no report (reason); tried again on a resume
A run is finished once runs/RUN_ID/metrics.json exists, so an interrupted evaluation keeps every
finished run and an evaluation started again skips them.
"""
import ctypes
import json
import os
import shutil
import signal
import subprocess
import time

from andabata_bringup.mission_spec import InputError
from andabata_bringup.world_view import load_world_view, mission_goal

PR_SET_PDEATHSIG = 1
EXIT_INPUT = 2   # run_mission and generate_world: bad input, nothing started
EXIT_INTERRUPTED = 130   # run_mission stopped by SIGINT/SIGTERM


def run_dir(out, run):
    return os.path.join(out, 'runs', run.run_id)


def is_finished(out, run):
    return os.path.isfile(os.path.join(run_dir(out, run), 'metrics.json'))


def write_atomic(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = '%s.%d.tmp' % (path, os.getpid())
    with open(tmp, 'w') as f:
        f.write(text)
    os.replace(tmp, path)


def failure_row(run, reason, **extra):
    row = dict(run.inputs(), success=False, reason=reason, evaluation_failure=True)
    row.update(extra)
    return row


def _world_file(out, run, tool):
    if not run.kind:
        return run.world_file, None
    path = os.path.join(out, 'worlds', '%s_%03d.yaml' % (run.kind, run.world_seed))
    if os.path.isfile(path):
        return path, None
    gen = subprocess.run(tool + ['andabata_bullet_sim', 'generate_world', '--kind', run.kind,
                                 '--seed', str(run.world_seed)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True)
    if gen.returncode == EXIT_INPUT:
        return None, 'refused by generate_world: %s' % gen.stderr.strip()[-300:]
    if gen.returncode != 0:
        return None, 'generate_world failed (exit %d): %s' % (gen.returncode,
                                                               gen.stderr.strip()[-300:])
    write_atomic(path, gen.stdout)
    return path, None


def _mission_file(out, run, world_file, distance):
    if run.mission != 'auto':
        return run.mission, None
    name = os.path.splitext(os.path.basename(world_file))[0]
    path = os.path.join(out, 'missions', '%s_%s.yaml' % (name, int(distance)))
    if not os.path.isfile(path):
        try:
            goal = mission_goal(load_world_view(world_file), distance)
        except InputError as err:
            return None, 'refused: %s' % err
        if goal is None:
            return None, 'no free goal %.0f m from the start' % distance
        write_atomic(path, '# auto mission of %s\nwaypoints:\n  - {east: %.2f, north: %.2f}\n'
                     % (os.path.basename(world_file), goal[0], goal[1]))
    return path, None


def _die_with_parent():
    # A worker that dies takes its mission with it (SIGTERM: run_mission stops its processes).
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def run_mission_command(run, world_file, mission_file, out_dir, tool, time_limit=None):
    cmd = tool + ['andabata_bringup', 'run_mission', '--no-progress', '--world', world_file,
                  '--mission', mission_file, '--seed', str(run.noise_seed), '--rtf', '0',
                  '--sync', '--keep-going', '--out', out_dir]
    if time_limit:
        cmd += ['--time-limit', str(time_limit)]
    if run.launch:
        cmd += ['--launch', run.launch]
    return cmd + list(run.launch_args)


def execute_run(run, out, wall_limit=3600.0, time_limit=None, distance=20.0, tool=('rosrun',)):
    """Runs one mission (unless finished) and returns its table row (never raises for a
    mission's failure: the row says why)."""
    tool = list(tool)
    final = run_dir(out, run)
    if is_finished(out, run):
        return read_row(out, run)
    world_file, problem = _world_file(out, run, tool)
    if problem is None:
        mission_file, problem = _mission_file(out, run, world_file, distance)
    if problem is not None:
        return record_failure(out, run, problem, refused=problem.startswith('refused'))
    partial = os.path.join(out, 'runs', '.partial', '%s.%d' % (run.run_id, os.getpid()))
    shutil.rmtree(partial, ignore_errors=True)
    os.makedirs(partial)
    cmd = run_mission_command(run, world_file, mission_file, partial, tool, time_limit)
    start = time.time()
    with open(os.path.join(partial, 'run_mission.log'), 'w') as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT,
                                preexec_fn=_die_with_parent)
        try:
            code = proc.wait(timeout=wall_limit)
            timed_out = False
        except subprocess.TimeoutExpired:
            # A hang past run_mission's own limits: Ctrl-C, so that it stops what it started.
            proc.send_signal(signal.SIGINT)
            try:
                code = proc.wait(timeout=90)
            except subprocess.TimeoutExpired:
                proc.kill()
                code = proc.wait()
            timed_out = True
    wall = time.time() - start
    if timed_out or code == EXIT_INTERRUPTED or not os.path.isfile(
            os.path.join(partial, 'metrics.json')):
        # An interrupted run's partial report stays in runs/.partial; the run is not finished.
        reason = ('wall-time limit %.0f s' % wall_limit if timed_out else
                  'interrupted' if code == EXIT_INTERRUPTED else
                  'run_mission exit %d without a report: %s' % (code, _tail(partial)))
        return record_failure(out, run, reason, exit_code=code, wall_s=wall)
    inputs = dict(run.inputs(), exit_code=code, eval_wall_s=wall, world_used=world_file,
                  mission_used=mission_file)
    write_atomic(os.path.join(partial, 'inputs.json'), json.dumps(inputs, indent=1))
    shutil.rmtree(final, ignore_errors=True)   # a leftover without metrics.json
    os.replace(partial, final)
    failure = os.path.join(out, 'failures', run.run_id + '.json')
    if os.path.isfile(failure):
        os.remove(failure)
    return read_row(out, run)


def _tail(folder, name='run_mission.log', chars=300):
    try:
        with open(os.path.join(folder, name)) as f:
            return ' '.join(f.read()[-chars:].split())
    except OSError:
        return ''


def record_failure(out, run, reason, **extra):
    row = failure_row(run, reason, **extra)
    write_atomic(os.path.join(out, 'failures', run.run_id + '.json'), json.dumps(row, indent=1))
    return row


def flatten(d, prefix=''):
    """{'latency_ms': {'map': {'median': 3}}} -> {'latency_ms.map.median': 3}."""
    flat = {}
    for k, v in d.items():
        key = prefix + str(k)
        if isinstance(v, dict):
            flat.update(flatten(v, key + '.'))
        elif isinstance(v, (list, tuple)):
            flat[key] = json.dumps(v)
        else:
            flat[key] = v
    return flat


def read_row(out, run):
    """The table row of a finished run: its inputs and every key of its metrics.json."""
    folder = run_dir(out, run)
    with open(os.path.join(folder, 'metrics.json')) as f:
        metrics = json.load(f)
    try:
        with open(os.path.join(folder, 'inputs.json')) as f:
            inputs = json.load(f)
    except OSError:
        inputs = run.inputs()
    row = dict(inputs)
    row.update(flatten(metrics))
    row['evaluation_failure'] = False
    return row
