from andabata_bringup.launch_log import LaunchLog, LogFollower, node_name
from andabata_bringup.launch_supervisor import EventWriter

EVENTS = """started robot_state_publisher-1 101
started sim-2 102
started traversability_classifier-3 103
died traversability_classifier-3 1 respawn
started mission_client-4 104
finished mission_client-4
died sim-2 None final
restarted traversability_classifier-3
started traversability_classifier-3 105
"""


def test_started_died_and_finished():
    log = LaunchLog()
    log.feed(EVENTS)
    assert log.pids() == [101, 102, 104, 105]
    assert log.died == [('traversability_classifier', 1), ('sim', None)]
    assert log.finished == ['mission_client']
    assert log.restarted == ['traversability_classifier']
    assert log.final == ['sim']   # no respawn="true": the mission ends at once


def test_lines_split_across_reads():
    log = LaunchLog()
    for i in range(0, len(EVENTS), 5):
        log.feed(EVENTS[i:i + 5])
    assert log.died == [('traversability_classifier', 1), ('sim', None)]
    assert log.started['traversability_classifier-3'] == 105


def test_follower_reads_only_new_text(tmp_path):
    path = tmp_path / 'launch_events.log'
    follower = LogFollower(str(path))
    assert follower.poll().pids() == []
    path.write_text('started a-1 7\n')
    assert follower.poll().pids() == [7]
    with open(path, 'a') as f:
        f.write('died a-1 -9 final\n')
    assert follower.poll().died == [('a', -9)]
    assert follower.poll().died == [('a', -9)]


def test_node_name_strips_the_counter():
    assert node_name('scan_assembler-12') == 'scan_assembler'
    assert node_name('ns/odometry-3') == 'ns/odometry'


def test_the_supervisors_events_read_back_as_what_happened():
    """EventWriter fed as roslaunch's process monitor calls it: a respawn="true" process is
    reported dead at every poll until it restarts, a required one once."""
    lines, pids = [], {}
    writer = EventWriter(lines.append, pids.get, respawns=lambda name: name == 'classifier-2')
    pids.update({'sim-1': 10, 'classifier-2': 11, 'client-3': 12})
    writer.poll(['sim-1', 'classifier-2', 'client-3'])
    writer.poll(['sim-1', 'classifier-2', 'client-3'])        # nothing new
    for _ in range(3):                                          # waiting for respawn_delay
        writer.process_died('classifier-2', -9)
    pids['classifier-2'] = 13
    writer.poll(['sim-1', 'classifier-2', 'client-3'])
    writer.process_died('classifier-2', 1)                     # the new process dies too
    writer.process_died('client-3', 0)
    del pids['client-3']
    writer.process_died('sim-1', None)
    log = LaunchLog()
    log.feed(''.join(line + '\n' for line in lines))
    assert log.pids() == [10, 12, 13]
    assert log.died == [('classifier', -9), ('classifier', 1), ('sim', None)]
    assert log.restarted == ['classifier'] and log.finished == ['client']
    assert log.final == ['sim']
