"""What run_mission records during a mission, from plain values (no rospy inside).

run_mission's node subscribes to the run's topics, turns each message into numbers and calls
MissionRecorder, which fills the MissionLog and feeds the MissionMonitor (outcome rules).
Everything here runs under one lock held by the caller's callbacks (`recorder.lock`).
"""
import struct
import threading
import time

import numpy as np

from andabata_msgs.cloud_arrays import CloudLayoutError, classified_points
from andabata_navigation.odometry import euler_from_quaternion
from andabata_navigation.waypoints import Geo, geo_to_local

# actionlib_msgs/GoalStatus values (the message constants, spelled out so that this module
# needs no ROS; test_recorder checks them against the message).
PENDING, ACTIVE, PREEMPTED, SUCCEEDED, ABORTED, REJECTED, PREEMPTING, RECALLING = range(8)
RUNNING = (ACTIVE, PREEMPTING, RECALLING)


def cloud_header(buff):
    """(stamp [s], points) read straight from a serialised PointCloud2 (no full decoding)."""
    _, secs, nsecs, n = struct.unpack_from('<IIII', buff, 0)
    height, width = struct.unpack_from('<II', buff, 16 + n)
    return secs + nsecs * 1e-9, height * width


def cloud_points(msg):
    """(N, 4) float32 x y z label of a classified PointCloud2, else None."""
    try:
        points, labels = classified_points(msg)
    except CloudLayoutError:
        return None
    return np.column_stack([points, labels]).astype(np.float32)


class MissionRecorder:
    """Fills `log` (MissionLog) and feeds `monitor` (MissionMonitor) during one mission.

    Times are sim seconds unless named wall; `clock` is the newest /clock, `clock_wall` the
    wall time it last advanced (for the stall check).
    """

    def __init__(self, log, monitor, world, truth_rate, cloud_stride, wall=time.monotonic):
        self.log, self.monitor, self.world = log, monitor, world
        self.wall = wall
        self.lock = threading.Lock()
        self.clock = None
        self.clock_wall = wall()
        self.goal_received = False
        self.t_goal = None
        self.wall_goal = None
        self.directions = {}             # (scan_id, map_index) -> (heading, goal, direction, valid)
        self.terminal = None             # (wall time, status, text) of a finished goal
        self.result_received = False
        self._truth_period = 1.0 / truth_rate
        self._cloud_stride = max(1, int(cloud_stride))
        self._last_truth = -1e9
        self._truth = []
        self._gps = []
        self._died_seen = 0
        self._dying = []                 # (wall time, node, exit code, its restarts then)
        self._played = None              # wall time rosbag play finished (playback)

    def now(self):
        return self.clock if self.clock is not None else 0.0

    def on_clock(self, t):
        if self.clock is None or t > self.clock:
            self.clock_wall = self.wall()
        self.clock = t
        self.monitor.on_clock(t)

    def on_collision(self, t, what):
        self.log.collisions.append((t, what))
        self.monitor.on_collision(t, what)

    def on_truth(self, t, position, orientation):
        """Ground truth: position (x, y, z) [m], orientation quaternion (x, y, z, w)."""
        x, y, z = position
        self.monitor.on_pose(t, x, y)
        if t - self._last_truth >= self._truth_period:
            self._last_truth = t
            self._truth.append((t, x, y, z) + euler_from_quaternion(*orientation))

    def on_gps(self, t, status, latitude, longitude):
        if status < 0 or self.world.datum is None:
            return
        datum = Geo(*self.world.datum[:2])
        e, n = geo_to_local(datum, Geo(latitude, longitude))
        self._gps.append((t, e, n))

    def arrival(self, topic, stamp):
        self.log.arrivals.setdefault(topic, {})[round(stamp, 6)] = self.wall()

    def on_levelled(self, stamp, points):
        self.arrival('points/levelled', stamp)
        self.log.levelled_points.append(int(points))

    def on_classified(self, stamp, points, cloud):
        """A classified 3D scan: its stamp, point count and (N, 4) x y z label (or None)."""
        self.arrival('points/classified', stamp)
        entry = {'stamp': stamp, 'points': int(points)}
        if cloud is not None:
            labels = cloud[:, 3].astype(int)
            entry.update({'label_%d' % k: int(np.sum(labels == k)) for k in range(4)})
            if len(self.log.scans) % self._cloud_stride == 0:
                self.log.clouds[round(stamp, 6)] = cloud
        self.log.scans.append(entry)

    def on_map(self, polar_map):
        """A PolarMap (scan_stamp already rounded by the caller or not)."""
        polar_map.scan_stamp = round(polar_map.scan_stamp, 6)
        if polar_map.map_index == 0:
            self.arrival('traversability_map', polar_map.scan_stamp)
        self.log.maps.append(polar_map)

    def on_direction(self, scan_id, map_index, heading, goal_direction, direction, valid):
        self.directions[(scan_id, map_index)] = (heading, goal_direction, direction, bool(valid))

    def goal_started(self, stamp):
        """The first sign of a goal (its message, feedback or status): the mission starts at
        the goal's own stamp, so a late connection to the client loses nothing."""
        self.goal_received = True
        if self.t_goal is None:
            self.t_goal = stamp if stamp > 0 else self.now()
            self.wall_goal = self.wall()
            self.monitor.start(self.t_goal)

    def on_status(self, statuses):
        """The action server's status list: (status, goal stamp [s], text) per goal."""
        for status, stamp, text in statuses:
            if status == PENDING:
                continue
            self.goal_started(stamp)
            if status not in RUNNING and self.terminal is None:
                self.terminal = (self.wall(), status, text)

    def result_missed(self, wait):
        """The server's status says the goal ended but no result arrived within wait [s]."""
        return (self.terminal is not None and not self.result_received
                and self.wall() - self.terminal[0] > wait)

    def end_from_status(self):
        _, status, text = self.terminal
        self.monitor.on_result(status == SUCCEEDED, text or 'goal ended with status %d' % status,
                               self.monitor.waypoints_reached)

    def _waypoints_until(self, index):
        while len(self.log.waypoint_times) < index:
            self.log.waypoint_times.append(self.now())

    def on_feedback(self, goal_stamp, current_index):
        self.goal_started(goal_stamp)
        self._waypoints_until(current_index)
        self.monitor.on_feedback(current_index)

    def on_result(self, success, reason, waypoints_reached):
        self.result_received = True
        self._waypoints_until(waypoints_reached)
        self.monitor.on_result(success, reason, waypoints_reached)

    def watch(self, launch, since, startup, playback=False, interrupted=False,
              launch_code=None, where='.'):
        """Ends the mission when the run itself goes wrong; call it every poll, under the lock.

        launch: the LaunchLog of roslaunch's output; since: wall time the run started;
        startup: mission.yaml's `startup` limits [s]; launch_code: roslaunch's exit code once
        it has exited, else None; where: the report folder (named in messages).
        """
        wall = self.wall()
        for name, code in launch.died[self._died_seen:]:
            self._dying.append((wall, name, code, launch.restarted.count(name)))
        self._died_seen = len(launch.died)
        for name in launch.restarted[len(self.log.respawns):]:
            self.log.respawns.append((self.now(), name))
        # A death ends the mission unless roslaunch respawns the node within respawn_wait (at
        # once for a node without respawn="true").
        dying = []
        for died, name, code, restarts in self._dying:
            if launch.restarted.count(name) > restarts:
                continue
            if (wall - died > startup['respawn_wait'] or launch_code is not None
                    or name in launch.final):
                self.monitor.on_node_died(name, code)
            else:
                dying.append((died, name, code, restarts))
        self._dying = dying
        if self._played is None and 'rosbag_play' in launch.finished:
            self._played = wall
        if interrupted:
            self.monitor.on_interrupt()
        elif not playback and self.result_missed(3.0):
            self.end_from_status()
        elif self._played is not None and wall - self._played > startup['playback_drain']:
            self.monitor.finish(True, 'playback finished')
        elif launch_code is not None:
            self.monitor.finish(False, 'roslaunch exited (code %s); see %s/roslaunch.log'
                                % (launch_code, where))
        elif not self.goal_received and wall - since > startup['goal_timeout']:
            missing = 'no /clock from the simulator' if self.clock is None else \
                'no goal from the mission client'
            self.monitor.finish(False, 'mission did not start within %.0f s: %s'
                                % (startup['goal_timeout'], missing))
        elif self.clock is not None and wall - self.clock_wall > startup['clock_stall_timeout']:
            self.monitor.finish(False, 'simulator stalled: /clock did not advance for %.0f s'
                                % startup['clock_stall_timeout'])

    def finish(self):
        """Moves the buffers into the log and gives each map its chosen direction."""
        self.log.truth = np.array(self._truth, dtype=float).reshape(-1, 7)
        self.log.gps = np.array(self._gps, dtype=float).reshape(-1, 3)
        for m in self.log.maps:
            d = self.directions.get((m.scan_id, m.map_index))
            if d is not None:
                m.heading, m.goal_direction, m.direction, m.valid = d
        self.log.t_start = self.t_goal
        self.log.t_end = self.clock
