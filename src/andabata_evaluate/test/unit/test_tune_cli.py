"""andabata_tune refuses a bad search space or seeds before anything runs (exit 2)."""
import os
import shutil
import subprocess
import sys

import pytest

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), 'scripts', 'andabata_tune')
pytestmark = pytest.mark.skipif(shutil.which('rosrun') is None or 'ROS_PACKAGE_PATH' not in
                                os.environ, reason='needs the sourced workspace (rospkg)')


def tune(tmp_path, *args):
    out = tmp_path / 'study'
    res = subprocess.run([sys.executable, SCRIPT, '--out', str(out)] + list(args),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, timeout=120)
    return res, out


@pytest.mark.parametrize('args, message', [
    (['--only', 'reactive_navigator/k9'], 'not in the search space: reactive_navigator/k9'),
    (['--seeds', '298-301'], 'tuning seeds must be in 1-99, got [298, 299, 300, 301]'),
    (['--test-seeds', '5'], 'test seeds must be in 300-999'),
    (['--trials', '0'], '--trials must be >= 1'),
    (['nav_overlay:=x.yaml'], 'nav_overlay:= is set by andabata_tune'),
    (['rtf=2'], "launch argument 'rtf=2' is not name:=value"),
])
def test_bad_input_is_refused_before_any_run(tmp_path, args, message):
    res, out = tune(tmp_path, *args)
    assert res.returncode == 2, res.stderr
    assert message in res.stderr
    assert not out.exists()


def test_an_unknown_name_in_the_space_file_is_refused(tmp_path):
    space = tmp_path / 'space.yaml'
    space.write_text('reactive_navigator/k1: [0, 1]\nreactive_navigator/gain: [0, 1]\n')
    res, out = tune(tmp_path, '--space', str(space))
    assert res.returncode == 2
    assert "unknown parameter 'reactive_navigator/gain'" in res.stderr
    assert not out.exists()
