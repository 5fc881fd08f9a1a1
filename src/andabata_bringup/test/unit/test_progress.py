import pytest

from andabata_bringup.outcome import Limits, MissionMonitor
from andabata_bringup.progress import Progress, RtfMeter, progress_text


def test_the_line_shows_time_distance_waypoint_and_rtf():
    m = MissionMonitor(Limits(), waypoints=[[3, 4], [10, 0]])
    m.start(0.0)
    m.on_pose(0.0, 0.0, 0.0)
    m.on_pose(12.0, 0.0, 0.0)
    assert progress_text(m, 2.5, 'running', 300) == \
        'running 12/300 s sim | 0.0 m | waypoint 1/2 at 5.0 m | rtf 2.5x'
    m.on_feedback(2)  # past the last one: shown as the last
    assert 'waypoint 2/2' in progress_text(m, 0.0, 'running', 300)


def test_rtf_over_windows_of_wall_time():
    meter = RtfMeter(window=2.0)
    assert meter.update(None, 0.0) == 0.0
    assert meter.update(10.0, 0.0) == 0.0
    assert meter.update(13.0, 1.0) == 0.0      # window not over yet
    assert meter.update(16.0, 2.0) == pytest.approx(3.0)
    assert meter.update(17.0, 3.0) == pytest.approx(3.0)


def test_without_a_bar_lines_go_to_stderr(capsys):
    p = Progress(100, enabled=False)
    p.update(None, 1.0, 'running')  # nothing to draw
    p.write('hello')
    p.close()
    assert capsys.readouterr().err == 'hello\n'
