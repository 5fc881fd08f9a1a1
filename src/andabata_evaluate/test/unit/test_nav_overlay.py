"""A study's overlay reaches the navigation nodes through every launch file that starts them:
roslaunch's own parameter dump (no master, nothing started) of the real launch files."""
import os
import shutil
import subprocess

import pytest
import yaml

from andabata_evaluate import tuning

pytestmark = pytest.mark.skipif(shutil.which('roslaunch') is None or 'ROS_PACKAGE_PATH' not in
                                os.environ, reason='needs the sourced workspace (roslaunch)')


def dumped(package, launch, *args):
    res = subprocess.run(['roslaunch', '--dump-params', package, launch] + list(args),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=600)
    assert res.returncode == 0, res.stderr
    return yaml.safe_load(res.stdout)


@pytest.mark.parametrize('package, launch', [
    ('andabata_navigation', 'navigation.launch'),
    ('andabata_bringup', 'mission.launch'),
    ('andabata_bringup', 'robot.launch'),
])
def test_overlay_wins_over_navigation_yaml(tmp_path, package, launch):
    overlay = tmp_path / 'best_overlay.yaml'
    overlay.write_text(tuning.overlay_yaml({'reactive_navigator/k1': 0.42,
                                            'steering_node/g': 1.7}, 'test'))
    plain = dumped(package, launch)
    tuned = dumped(package, launch, 'nav_overlay:=%s' % overlay)
    assert plain['/reactive_navigator/k1'] != 0.42
    assert tuned['/reactive_navigator/k1'] == 0.42
    assert tuned['/steering_node/g'] == 1.7
    # everything else is navigation.yaml's
    assert tuned['/reactive_navigator/k2'] == plain['/reactive_navigator/k2']
