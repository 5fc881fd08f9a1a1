"""roslaunch through its Python API, reporting what its processes do as event lines.

    python3 -m andabata_bringup.launch_supervisor EVENTS LAUNCH_FILE [name:=value ...]

run_mission runs this in place of the `roslaunch` command (same child process, same console
output in DIR/roslaunch.log). Deaths come from a roslaunch.pmon.ProcessListener and pids from
ProcessMonitor.get_process(), both public API of ros_comm 1.15 and 1.17, instead of roslaunch's
console text. EVENTS gets one line per event (launch_log.LaunchLog reads them):

    started <process> <pid>   died <process> <exit code|None> respawn|final
    finished <process>        restarted <process> (a respawn="true" process started again)

`final`: the process has no respawn="true", so run_mission ends the mission at once instead of
waiting for it to come back (respawn_wait is wall time: on a fast machine the sim would run
into another end, e.g. stuck, first).
"""
import sys
import time

POLL = 0.1  # [s] wall time between looks at the process monitor (roslaunch's own period)


class EventWriter:
    """Turns the process monitor's callbacks and its processes' pids into event lines.

    write(line) takes each line; pid_of(name) is the pid of a registered process (None
    unknown); respawns(name): whether roslaunch will start it again. The monitor calls process_died every poll while a respawn="true" process waits
    for its respawn_delay: each death is reported once (by process and pid).
    """

    def __init__(self, write, pid_of, respawns=lambda name: False):
        self.write = write
        self.pid_of = pid_of
        self.respawns = respawns
        self.pids = {}        # process name -> pid last reported started
        self._dead = set()    # (process name, pid) already reported dead

    def process_died(self, process_name, exit_code):
        self.poll([process_name])  # one that died before the main loop saw it start
        key = (process_name, self.pid_of(process_name) or self.pids.get(process_name))
        if key in self._dead:
            return
        self._dead.add(key)
        if exit_code == 0:
            self.write('finished %s' % process_name)
        else:
            self.write('died %s %s %s' % (process_name, exit_code,
                                          'respawn' if self.respawns(process_name) else 'final'))

    def poll(self, names):
        """names: the processes registered now; reports the new ones and the restarted."""
        for name in names:
            pid = self.pid_of(name)
            if pid is None or pid <= 0 or self.pids.get(name) == pid:
                continue
            if name in self.pids:
                self.write('restarted %s' % name)
            self.pids[name] = pid
            self.write('started %s %d' % (name, pid))


def main(argv):
    import roslaunch
    import roslaunch.parent
    import roslaunch.pmon
    import roslaunch.rlutil

    events_path, launch_file, launch_args = argv[0], argv[1], argv[2:]
    with open(events_path, 'w', buffering=1) as events:
        parent = None

        def process(name):
            return parent.pm.get_process(name) if parent is not None and parent.pm else None

        def pid_of(name):
            return getattr(process(name), 'pid', None)

        def respawns(name):  # the monitor calls its listeners before it unregisters the dead
            return bool(getattr(process(name), 'respawn', False))

        class Listener(roslaunch.pmon.ProcessListener):
            def process_died(self, process_name, exit_code):
                writer.process_died(process_name, exit_code)

        writer = EventWriter(lambda line: events.write(line + '\n'), pid_of, respawns)
        run_id = roslaunch.rlutil.get_or_generate_uuid(None, False)
        roslaunch.configure_logging(run_id)
        parent = roslaunch.parent.ROSLaunchParent(run_id, [(launch_file, launch_args)],
                                                  process_listeners=[Listener()])
        parent.start()  # the monitor's signal handlers: SIGINT/SIGTERM shut it down
        try:  # roslaunch's own main loop (ROSLaunchRunner.spin), watching the processes
            while not parent.pm.done:
                time.sleep(POLL)
                parent.spin_once()
                writer.poll(parent.pm.get_active_names())
        finally:
            parent.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
