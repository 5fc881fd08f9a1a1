from andabata_bringup.launch_log import LaunchLog, LogFollower, node_name

OUTPUT = """started roslaunch server http://localhost:40000/
process[robot_state_publisher-1]: started with pid [101]
process[sim-2]: started with pid [102]
process[traversability_classifier-3]: started with pid [103]
[traversability_classifier-3] process has died [pid 103, exit code 1, cmd /x/y __name:=c].
log file: /root/.ros/log/x/traversability_classifier-3*.log
process[mission_client-4]: started with pid [104]
[mission_client-4] process has finished cleanly
[sim-2] process has died without exit code [pid 102, cmd a b].
[traversability_classifier-3] restarting process
"""


def test_started_died_and_finished():
    log = LaunchLog()
    log.feed(OUTPUT)
    assert log.pids() == [101, 102, 103, 104]
    assert log.died == [('traversability_classifier', 1), ('sim', None)]
    assert log.finished == ['mission_client']
    assert log.restarted == ['traversability_classifier']


def test_lines_split_across_reads_and_required_nodes():
    log = LaunchLog()
    text = ('process[a-1]: started with pid [7]\n' + '=' * 20 +
            'REQUIRED process [bullet_sim-2] has died!\nprocess has died [pid 8, exit code 3, '
            'cmd x].\n' + '=' * 20 + 'REQUIRED process [rosbag_play-3] has died!\n'
            'process has finished cleanly\nlog file: x\n')
    for i in range(0, len(text), 5):
        log.feed(text[i:i + 5])
    assert log.started == {'a-1': 7}
    assert log.died == [('bullet_sim', 3)]
    assert log.finished == ['rosbag_play']


def test_follower_reads_only_new_text(tmp_path):
    path = tmp_path / 'roslaunch.log'
    follower = LogFollower(str(path))
    assert follower.poll().pids() == []
    path.write_text('process[a-1]: started with pid [7]\n')
    assert follower.poll().pids() == [7]
    with open(path, 'a') as f:
        f.write('[a-1] process has died [pid 7, exit code -9, cmd a].\n')
    assert follower.poll().died == [('a', -9)]
    assert follower.poll().died == [('a', -9)]


def test_node_name_strips_the_counter():
    assert node_name('scan_assembler-12') == 'scan_assembler'
    assert node_name('ns/odometry-3') == 'ns/odometry'


def test_coloured_lines():
    log = LaunchLog()
    log.feed('\x1b[1mprocess[sim-1]: started with pid [5]\x1b[0m\n'
             '\x1b[1m[rosbag_play-11] process has finished cleanly\n'
             '\x1b[31m[odometry_node-4] process has died [pid 9, exit code 1, cmd x].\x1b[0m\n'
             '\x1b[31m' + '=' * 10 + 'REQUIRED process [traversability_classifier-6] has died!\n'
             'process has died [pid 10, exit code -9, cmd y].\n')
    assert log.started == {'sim-1': 5}
    assert log.finished == ['rosbag_play']
    assert log.died == [('odometry_node', 1), ('traversability_classifier', -9)]
