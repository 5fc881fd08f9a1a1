"""Runs one simulated mission end to end and writes its report.

    rosrun andabata_bringup run_mission [--world W.yaml] [--mission M.yaml] [--seed N]
                                        [--rtf X] [--out DIR] [--record] [--sync]

Starts a private ROS master on a free port (several missions can run side by side), launches
mission.launch (simulator, perception, navigation, mission client, optional rosbag record) with
ROS_MASTER_URI pointing at it, follows the mission with a progress bar, stops on success or
failure (collision, ditch, stuck, timeout, a dead node) or Ctrl-C, stops every process it
started, and writes metrics.json, the figures and report.html into DIR. Exit status: 0 only when
every waypoint was reached; 1 mission failed; 2 bad input (nothing started); 130 interrupted.
"""
import argparse
import os
import signal
import sys
import threading
import time

import rospkg
import yaml

from andabata_bringup import mission_spec, world_view
from andabata_bringup.mission_log import MissionLog
from andabata_bringup.outcome import Limits, MissionMonitor, time_limit_for
from andabata_bringup.processes import Processes, free_port
from andabata_bringup.progress import Progress, RtfMeter
from andabata_bringup.report import write_report

EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
# Launch arguments run_mission sets from its own options.
RESERVED = ('world', 'mission', 'seed', 'real_time_factor', 'out', 'record', 'synchronous')
RESERVED_PLAYBACK = ('bag', 'world', 'mission', 'rate')


def package_path(name):
    return rospkg.RosPack().get_path(name)


def parse_args(argv):
    bringup = package_path('andabata_bringup')
    parser = argparse.ArgumentParser(prog='run_mission', description=__doc__.splitlines()[0])
    parser.add_argument('--world', default=os.path.join(
        package_path('andabata_bullet_sim'), 'worlds', 'default.yaml'), help='world file (YAML)')
    parser.add_argument('--mission', default=os.path.join(bringup, 'missions',
                                                          'three_waypoints.yaml'),
                        help='mission file (YAML)')
    parser.add_argument('--seed', default='0', help='sensor-noise seed (non-negative integer)')
    parser.add_argument('--rtf', default='1', help='real-time factor (0 = as fast as possible)')
    parser.add_argument('--out', default='results/mission', help='report folder')
    parser.add_argument('--record', action='store_true', help='rosbag record the sensor topics')
    parser.add_argument('--sync', action='store_true',
                        help="simulator's synchronous mode (outcome independent of machine load)")
    parser.add_argument('--time-limit', type=float, default=None,
                        help='sim-time limit [s] (default: from the route length)')
    parser.add_argument('--playback', metavar='BAG',
                        help='play a bag recorded with --record through perception and '
                             'navigation (playback.launch) instead of simulating')
    parser.add_argument('--cloud-stride', type=int, default=None,
                        help='keep every n-th classified cloud in mission_log.npz '
                             '(1 = all, for comparing a playback)')
    parser.add_argument('--keep-going', action='store_true',
                        help='do not stop on collisions (count them)')
    parser.add_argument('--no-progress', action='store_true', help='no progress bar')
    parser.add_argument('--config', default=os.path.join(bringup, 'config', 'mission.yaml'),
                        help='limits and timeouts (YAML)')
    parser.add_argument('--launch', default=None, help=argparse.SUPPRESS)
    parser.add_argument('launch_args', nargs='*', metavar='name:=value',
                        help='extra arguments passed to mission.launch')
    return parser.parse_args(argv)


def validate(args):
    """Everything checked before a process starts; raises InputError naming the problem."""
    seed = mission_spec.check_seed(args.seed)
    rtf = mission_spec.check_rtf(args.rtf)
    mission_spec.check_out_dir(args.out)
    if not os.path.isfile(args.world):
        raise mission_spec.InputError('world file not found: %s' % args.world)
    world = world_view.load_world_view(args.world)
    waypoints, radius, speed, start = mission_spec.load_mission(args.mission, world.datum)
    mission_spec.check_waypoints_in_world(waypoints, world, args.mission)
    if args.time_limit is not None and not args.time_limit > 0:
        raise mission_spec.InputError('--time-limit must be > 0 s, got %r' % args.time_limit)
    if args.playback is not None and not os.path.isfile(args.playback):
        raise mission_spec.InputError('bag not found: %s' % args.playback)
    if args.cloud_stride is not None and args.cloud_stride < 1:
        raise mission_spec.InputError('--cloud-stride must be >= 1, got %r' % args.cloud_stride)
    launch_file = launch_file_of(args)
    extra = mission_spec.check_launch_args(args.launch_args,
                                           mission_spec.declared_args(launch_file),
                                           RESERVED_PLAYBACK if args.playback else RESERVED)
    if not os.path.isfile(args.config):
        raise mission_spec.InputError('config file not found: %s' % args.config)
    with open(args.config) as f:
        config = yaml.safe_load(f)
    spec = mission_spec.MissionSpec(world_file=os.path.abspath(args.world),
                                    mission_file=os.path.abspath(args.mission),
                                    waypoints=waypoints, proximity_radius=radius, speed=speed,
                                    start=start or world.start, seed=seed, rtf=rtf,
                                    extra=extra)
    return spec, world, config, launch_file


def launch_file_of(args):
    return args.launch or os.path.join(package_path('andabata_bringup'), 'launch',
                                       'playback.launch' if args.playback else 'mission.launch')


def launch_arguments(spec, args):
    out = os.path.abspath(args.out)
    if args.playback:
        return ['bag:=%s' % os.path.abspath(args.playback), 'world:=%s' % spec.world_file,
                'mission:=%s' % spec.mission_file, 'rate:=%g' % (spec.rtf or 1.0)] + spec.extra
    launch_args = ['world:=%s' % spec.world_file, 'mission:=%s' % spec.mission_file,
                   'seed:=%d' % spec.seed, 'real_time_factor:=%g' % spec.rtf,
                   'out:=%s' % out, 'record:=%s' % str(args.record).lower(),
                   'synchronous:=%s' % str(args.sync).lower()]
    return launch_args + spec.extra


def mission_limits(args, spec, config):
    """The outcome rules: mission.yaml's limits, the options' time limit and --keep-going; a
    playback lasts as long as its bag and is not judged."""
    lim = config['limits']
    start_xy = spec.start[:2] if spec.start else (0.0, 0.0)
    time_limit = args.time_limit or time_limit_for(start_xy, spec.waypoints, spec.speed,
                                                   lim['time_limit_factor'],
                                                   lim['time_limit_margin'])
    if args.playback:
        import rosbag
        with rosbag.Bag(args.playback) as bag:
            time_limit = bag.get_end_time() - bag.get_start_time()
    return Limits(time_limit=time_limit, stuck_time=lim['stuck_time'],
                  stuck_distance=lim['stuck_distance'],
                  stop_on_collision=lim['stop_on_collision'] and not args.keep_going,
                  stop_on_ditch=lim['stop_on_ditch'], judge=not args.playback)


def run(args):
    try:
        spec, world, config, launch_file = validate(args)
    except mission_spec.InputError as err:
        print('run_mission: %s' % err, file=sys.stderr)
        return EXIT_INPUT
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    limits = mission_limits(args, spec, config)
    time_limit = limits.time_limit
    if args.cloud_stride is not None:
        config['log']['cloud_stride'] = args.cloud_stride

    monitor = MissionMonitor(limits, [d.polygon for d in world.ditches()], spec.waypoints,
                             spec.proximity_radius)
    log = MissionLog(waypoints=spec.waypoints, proximity_radius=spec.proximity_radius,
                     start=spec.start, world_name=spec.world_file,
                     mission_name=spec.mission_file, seed=spec.seed)

    interrupted = threading.Event()
    previous = signal.signal(signal.SIGINT, lambda *_: interrupted.set())
    signal.signal(signal.SIGTERM, lambda *_: interrupted.set())
    procs = Processes(out, free_port(), config)
    recorder = None
    progress = Progress(time_limit, not args.no_progress)
    wall_start = time.monotonic()
    try:
        procs.start_master()
        os.environ.update(ROS_MASTER_URI=procs.env['ROS_MASTER_URI'],
                          ROS_HOSTNAME=procs.env['ROS_HOSTNAME'])
        import rospy
        rospy.set_param('/use_sim_time', True)
        rospy.init_node('run_mission', anonymous=False, disable_signals=True,
                        disable_rosout=False)
        from andabata_bringup.topic_recorder import TopicRecorder
        recorder = TopicRecorder(log, monitor, world, config)
        procs.start_launch(launch_file, launch_arguments(spec, args))
        meter = RtfMeter()
        announced = False
        while True:
            launch = procs.follower.poll()
            with recorder.lock:
                recorder.watch(launch, wall_start, config['startup'], playback=bool(args.playback),
                               interrupted=interrupted.is_set(),
                               launch_code=procs.launch.returncode if procs.launch_exited()
                               else None, where=out)
                rtf = meter.update(recorder.clock, time.monotonic())
                state = 'running' if recorder.goal_received else 'starting'
                running = monitor.running
                started = recorder.goal_received and not announced
            if started:
                announced = True
                progress.write('run_mission: mission started at t=%.1f s (sim), limit %.0f s'
                               % (recorder.t_goal, time_limit))
            progress.update(monitor, rtf, state)
            if not running:
                break
            time.sleep(0.2)
    except Exception as err:  # a failure of the tool itself still stops everything
        monitor.finish(False, 'run_mission error: %s' % err)
    finally:
        progress.close()
        wall_end = time.monotonic()
        if recorder is not None:
            recorder.finish()
            if recorder.wall_goal is not None:
                log.wall_duration_s = wall_end - recorder.wall_goal
        print('run_mission: stopping...', file=sys.stderr)
        procs.stop()
        try:
            import rospy
            rospy.signal_shutdown('mission over')
        except ImportError:
            pass
        signal.signal(signal.SIGINT, previous)
    success, reason = monitor.outcome
    log.success, log.reason = success, reason
    log.waypoints_reached = monitor.waypoints_reached
    metrics = write_report(out, log, world)
    log.save(os.path.join(out, 'mission_log.npz'))
    left = procs.leftovers()
    if left:
        print('run_mission: processes still running: %s' % left, file=sys.stderr)
    print('run_mission: %s - %s; %d/%d waypoints, %.1f m in %.0f s sim, %d collisions, '
          'rtf %.1f' % ('SUCCESS' if success else 'FAILED', reason, metrics['waypoints_reached'],
                        metrics['waypoints_total'], metrics['path_length_m'],
                        metrics['duration_s'], metrics['collisions'], metrics['rtf'] or 0.0))
    print('run_mission: report in %s' % os.path.join(out, 'report.html'))
    if success:
        return EXIT_OK
    return EXIT_INTERRUPTED if interrupted.is_set() else EXIT_FAILED


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    return run(args)

