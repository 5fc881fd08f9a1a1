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
    # Stopped, not waited out: each stand-in would sleep 600 s (no tighter bound: on a loaded
    # host the two runs' set-up alone once took 184 s of wall time in CI).
    assert time.time() - start < 600
    for run, row in zip((first, second), rows):
        assert not row['success'] and row['evaluation_failure']
        assert row['reason'] == 'wall-time limit 2 s'
        assert not is_finished(out, run)
        assert os.path.isfile(os.path.join(out, 'failures', run.run_id + '.json'))


def test_an_auto_mission_goes_to_the_world_s_goal_else_ahead_and_a_bad_world_is_refused(
        tmp_path):
    # A stand-in for run_mission that leaves no report: only the mission the runner wrote counts.
    out = str(tmp_path / 'eval')
    worlds = {'goal': 'extent: [50, 50]\nterrain: {type: flat}\ngoal: {x: 12.5, y: -3.0}\n',
              'open': 'extent: [50, 50]\nterrain: {type: flat}\nstart: {x: -5, y: 2, yaw: 0}\n',
              'bad': 'extent: [50, 50]\nterrain: {type: lava}\n'}
    for name, text in worlds.items():
        (tmp_path / (name + '.yaml')).write_text(text)
    runs = make_grid(world_files=[str(tmp_path / (n + '.yaml')) for n in worlds])
    rows = [execute_run(run, out, distance=10.0, tool=(sys.executable, '-c', 'pass'))
            for run in runs]
    missions = {n: (tmp_path / 'eval' / 'missions' / (n + '_10.yaml')) for n in worlds}
    assert '{east: 12.50, north: -3.00}' in missions['goal'].read_text()
    assert '{east: 5.00, north: 2.00}' in missions['open'].read_text()
    assert not missions['bad'].exists()
    assert rows[2]['reason'].startswith('refused: world file') and rows[2]['refused']
    assert 'without a report' in rows[0]['reason']


def test_flatten_keeps_every_metrics_key():
    flat = flatten({'a': 1, 'latency_ms': {'map': {'median': 2, 'n': 3}}, 'l': [1, 2]})
    assert flat == {'a': 1, 'latency_ms.map.median': 2, 'latency_ms.map.n': 3, 'l': '[1, 2]'}
