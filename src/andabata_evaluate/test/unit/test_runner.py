"""execute_run with the real run_mission (needs the built workspace: devel/setup.bash)."""
import os
import shutil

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
    row = execute_run(run, out, wall_limit=300)
    assert not row['success'] and row['evaluation_failure'] and row['exit_code'] == 2
    assert 'run_mission exit 2 without a report' in row['reason']
    assert not is_finished(out, run)
    assert os.path.isfile(os.path.join(out, 'failures', run.run_id + '.json'))


def test_flatten_keeps_every_metrics_key():
    flat = flatten({'a': 1, 'latency_ms': {'map': {'median': 2, 'n': 3}}, 'l': [1, 2]})
    assert flat == {'a': 1, 'latency_ms.map.median': 2, 'latency_ms.map.n': 3, 'l': '[1, 2]'}
