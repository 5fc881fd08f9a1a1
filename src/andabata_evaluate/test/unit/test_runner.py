"""execute_run with the real run_mission (needs the built workspace: devel/setup.bash)."""
import os
import shutil
import sys
import time

import pytest

from andabata_evaluate.grid import make_grid
from andabata_evaluate.runner import execute_run, flatten, is_finished

BRINGUP_TEST = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..',
                            'andabata_bringup', 'test')
needs_ros = pytest.mark.skipif(shutil.which('rosrun') is None or 'ROS_PACKAGE_PATH' not in
                               os.environ, reason='needs the sourced workspace (rosrun)')


@needs_ros
def test_a_mission_run_mission_refuses_is_recorded_failed_and_tried_again(tmp_path):
    out = str(tmp_path)
    mission = tmp_path / 'far.yaml'
    mission.write_text('waypoints:\n  - {east: 500.0, north: 0.0}\n')   # outside the world
    run, = make_grid(world_files=[os.path.join(BRINGUP_TEST, 'worlds', 'rock.yaml')],
                     mission=str(mission))
    row = execute_run(run, out, wall_limit=1800)   # generous: any load
    assert not row['success'] and row['evaluation_failure'] and row['exit_code'] == 2
    assert 'run_mission exit 2 without a report' in row['reason']
    assert not is_finished(out, run)
    assert os.path.isfile(os.path.join(out, 'failures', run.run_id + '.json'))


@needs_ros
def test_a_mission_past_run_mission_s_time_limit_is_a_finished_failed_run(tmp_path):
    # The per-run limit of run_mission (sim time) ends the mission; its report is kept.
    out = str(tmp_path)
    run, = make_grid(world_files=[os.path.join(BRINGUP_TEST, 'worlds', 'rock.yaml')],
                     mission=os.path.join(BRINGUP_TEST, 'missions', 'straight_25m.yaml'))
    row = execute_run(run, out, wall_limit=1800, time_limit=8)
    assert not row['success'] and not row.get('evaluation_failure')
    assert row['reason'].startswith('timeout'), row['reason']
    assert is_finished(out, run)


def test_a_run_that_hangs_past_the_wall_limit_is_stopped_and_the_runner_moves_on(tmp_path):
    # A stand-in for a hung run_mission: a process that sleeps whatever it is asked to run.
    out = str(tmp_path)
    first, second = make_grid(world_files=[os.path.join(BRINGUP_TEST, 'worlds', 'rock.yaml')],
                              mission=os.path.join(BRINGUP_TEST, 'missions', 'straight_10m.yaml'),
                              noise_seeds=[1, 2])
    hang = (sys.executable, '-c', 'import time; time.sleep(600)')
    start = time.time()
    rows = [execute_run(run, out, wall_limit=2, tool=hang) for run in (first, second)]
    assert time.time() - start < 120
    for run, row in zip((first, second), rows):
        assert not row['success'] and row['evaluation_failure']
        assert row['reason'] == 'wall-time limit 2 s'
        assert not is_finished(out, run)
        assert os.path.isfile(os.path.join(out, 'failures', run.run_id + '.json'))


def test_flatten_keeps_every_metrics_key():
    flat = flatten({'a': 1, 'latency_ms': {'map': {'median': 2, 'n': 3}}, 'l': [1, 2]})
    assert flat == {'a': 1, 'latency_ms.map.median': 2, 'latency_ms.map.n': 3, 'l': '[1, 2]'}
