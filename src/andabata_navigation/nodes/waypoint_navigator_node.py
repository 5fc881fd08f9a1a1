#!/usr/bin/env python3
"""waypoint_navigator: actionlib server `follow_waypoints` (andabata_msgs/FollowWaypoints).

Goal direction and proximity come from gps/fix only (geodesics, geographiclib). The mission state
goes to reactive_navigator and steering_node on `navigation_goal` (andabata_msgs/NavigationGoal)
at ~rate, with active = a mission runs and valid = a recent GPS fix gives the goal direction.
Results: all_reached | preempted | no_gps | timeout | stuck: <how long> | rejected: <why> |
unreachable: <why> (from reactive_navigator's motion_direction: its recovery chain is exhausted)
(a rejected goal is aborted before anything moves).

The datum of local waypoints is ~datum_latitude/~datum_longitude, or else the first good fix.
Until a first fix has come a mission waits (robot still), saying so.

Goals the navigation stack's way, beside the action: a geometry_msgs/PoseStamped on
move_base_simple/goal (rviz "2D Nav Goal"; any frame TF brings to odom) or a sensor_msgs/NavSatFix
on gps_goal becomes a one-waypoint follow_waypoints goal, as move_base does with its simple goal:
it preempts the running mission. A goal TF cannot place, or without a recent fix, is refused with
the reason (logged) and changes nothing.
"""
import sys
import threading

import actionlib
import diagnostic_updater
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalID
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import NavSatFix, NavSatStatus

from andabata_msgs.msg import (FollowWaypointsAction, FollowWaypointsActionGoal,
                               FollowWaypointsFeedback, FollowWaypointsGoal,
                               FollowWaypointsResult, MotionDirection, NavigationGoal, Waypoint)
from andabata_msgs.node_diagnostics import NodeDiagnostics
from andabata_navigation.waypoints import (Geo, Mission, MissionError, ProgressMonitor,
                                           check_geo, check_radius_and_speed, geo_goal,
                                           goal_from_offset, resolve_waypoints, transform_point)

FRAMES = {Waypoint.FRAME_GEOGRAPHIC: 'geo', Waypoint.FRAME_LOCAL: 'local'}


class WaypointNavigator:

    def __init__(self):
        self.default_radius = float(rospy.get_param('~proximity_radius'))
        self.v_max = float(rospy.get_param('robot/v_max'))
        self.gps_timeout = float(rospy.get_param('~gps_timeout'))
        self.fix_timeout = float(rospy.get_param('~fix_timeout'))
        self.mission_timeout = float(rospy.get_param('~mission_timeout'))
        self.rate = float(rospy.get_param('~rate'))
        self.no_progress_timeout = float(rospy.get_param('~no_progress_timeout'))
        self.no_progress_distance = float(rospy.get_param('~no_progress_distance'))
        ProgressMonitor(self.no_progress_timeout, self.no_progress_distance)  # checks them
        self.odom_frame = rospy.get_param('~odom_frame')
        self.base_frame = rospy.get_param('~base_frame')
        self.tf_timeout = float(rospy.get_param('~tf_timeout'))
        self.datum = self.read_datum()
        self.lock = threading.Lock()
        self.fix = None          # latest valid fix (Geo)
        self.fix_rx = None       # when it was received
        self.state = NavigationGoal(active=False, valid=False, direction=float('nan'),
                                    distance=float('nan'))
        # before any callback can tick a rate
        d = rospy.get_param('~diagnostics')
        self.diag = NodeDiagnostics()  # publishes every ~diagnostic_period (1 s)
        self.goal_rate = diagnostic_updater.HeaderlessTopicDiagnostic(
            'navigation_goal', self.diag, diagnostic_updater.FrequencyStatusParam(
                {'min': self.rate, 'max': self.rate}, float(d['tolerance']), int(d['window'])))
        self.pub = rospy.Publisher('navigation_goal', NavigationGoal, queue_size=5)
        self.unreachable = None  # (stamp, reason) of the navigator's exhausted recovery chain
        rospy.Subscriber('gps/fix', NavSatFix, self.on_fix, queue_size=5)
        rospy.Subscriber('motion_direction', MotionDirection, self.on_direction, queue_size=5)
        self.server = actionlib.SimpleActionServer('follow_waypoints', FollowWaypointsAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.tf = tf2_ros.Buffer(rospy.Duration(10.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.goal_count = 0
        self.goal_pub = rospy.Publisher('follow_waypoints/goal', FollowWaypointsActionGoal,
                                        queue_size=1)
        rospy.Subscriber('move_base_simple/goal', PoseStamped, self.on_pose_goal, queue_size=1)
        rospy.Subscriber('gps_goal', NavSatFix, self.on_geo_goal, queue_size=1)
        self.timer = rospy.Timer(rospy.Duration(1.0 / self.rate), self.on_timer, reset=True)
        self.diag.add('mission', self.diagnose)
        self.server.start()
        # actionlib's status timer (made by start()) dies when the clock jumps back (a bag
        # played with --loop): the same one, reset on such a jump
        status = self.server.action_server
        if status.status_timer is not None:
            status.status_timer.shutdown()
            status.status_timer = rospy.Timer(rospy.Duration(1.0 / status.status_frequency),
                                              status.publish_status_async, reset=True)

    def diagnose(self, stat):
        """OK idle or with a fresh fix; WARN in a mission without one (the robot stands)."""
        with self.lock:
            s, fix_rx = self.state, self.fix_rx
            active, valid, index, distance = s.active, s.valid, s.waypoint_index, s.distance
        age = float('inf') if fix_rx is None else (rospy.Time.now() - fix_rx).to_sec()
        if not active:
            stat.summary(DiagnosticStatus.OK, 'idle')
        elif valid:
            stat.summary(DiagnosticStatus.OK, 'mission: waypoint %d, %.1f m'
                         % (index + 1, distance))
        else:
            stat.summary(DiagnosticStatus.WARN, 'mission: no GPS fix for %.1f s' % age)
        stat.add('gps fix age [s]', '%.1f' % age)
        stat.add('datum', 'none' if self.datum is None else
                 '%.7f %.7f' % (self.datum.latitude, self.datum.longitude))

    @staticmethod
    def read_datum():
        """~datum_latitude/~datum_longitude if set (both or neither), else None."""
        if not any(rospy.has_param('~datum_' + k) for k in ('latitude', 'longitude')):
            rospy.loginfo('no ~datum_latitude/~datum_longitude: the first good GPS fix will be '
                          'the datum of local waypoints')
            return None
        datum = Geo(float(rospy.get_param('~datum_latitude')),
                    float(rospy.get_param('~datum_longitude')))
        check_geo(datum.latitude, datum.longitude, 'datum')
        return datum

    def place_goal(self, msg):
        """PoseStamped -> Geo: its offset from base_frame in odom_frame, put at the GPS fix."""
        stamp = msg.header.stamp
        frame = msg.header.frame_id
        if not frame:
            raise MissionError('goal has no frame_id')
        try:
            goal_tf = self.tf.lookup_transform(self.odom_frame, frame, stamp,
                                               rospy.Duration(self.tf_timeout))
            robot_tf = self.tf.lookup_transform(self.odom_frame, self.base_frame, rospy.Time(0),
                                                rospy.Duration(self.tf_timeout))
        except tf2_ros.TransformException as err:
            raise MissionError('no transform from %r to %r: %s' % (frame, self.odom_frame, err))
        p = msg.pose.position
        t, q = goal_tf.transform.translation, goal_tf.transform.rotation
        gx, gy, _ = transform_point((t.x, t.y, t.z), (q.x, q.y, q.z, q.w), (p.x, p.y, p.z))
        r = robot_tf.transform.translation
        with self.lock:
            fix, fix_rx = self.fix, self.fix_rx
        if fix is None or (rospy.Time.now() - fix_rx).to_sec() > self.fix_timeout:
            raise MissionError('no GPS fix in the last %.1f s to place it' % self.fix_timeout)
        return goal_from_offset(fix, gx - r.x, gy - r.y)

    def on_pose_goal(self, msg):
        try:
            self.send_goal(self.place_goal(msg), 'pose goal in %r' % msg.header.frame_id)
        except MissionError as err:
            rospy.logerr('move_base_simple/goal refused: %s' % err)

    def on_geo_goal(self, msg):
        try:
            goal = geo_goal(msg.status.status >= NavSatStatus.STATUS_FIX, msg.latitude,
                            msg.longitude)
        except MissionError as err:
            rospy.logerr('gps_goal refused: %s' % err)
            return
        self.send_goal(goal, 'GPS goal')

    def send_goal(self, geo, what):
        """A one-waypoint follow_waypoints goal on the action's own goal topic."""
        now = rospy.Time.now()
        self.goal_count += 1
        goal_id = GoalID(stamp=now, id='%s-%d-%.3f' % (rospy.get_name(), self.goal_count,
                                                       now.to_sec()))
        waypoint = Waypoint(frame=Waypoint.FRAME_GEOGRAPHIC, latitude=geo.latitude,
                            longitude=geo.longitude)
        rospy.loginfo('%s: waypoint at %.7f, %.7f' % (what, geo.latitude, geo.longitude))
        self.goal_pub.publish(FollowWaypointsActionGoal(
            header=rospy.Header(stamp=now), goal_id=goal_id,
            goal=FollowWaypointsGoal(waypoints=[waypoint])))

    def on_fix(self, msg):
        if msg.status.status < NavSatStatus.STATUS_FIX:
            rospy.logwarn_throttle(10.0, 'gps/fix without a fix (status %d)' % msg.status.status)
            return
        try:  # NaN and impossible values alike: the error names them
            check_geo(msg.latitude, msg.longitude, 'gps/fix')
        except MissionError as err:
            # Kept out: the last good fix goes stale, so the robot stops (fix_timeout) and the
            # mission ends no_gps (gps_timeout) instead of moving on from an impossible place.
            rospy.logerr_throttle(5.0, '%s: ignored' % err)
            return
        with self.lock:
            self.fix, self.fix_rx = Geo(msg.latitude, msg.longitude), rospy.Time.now()
            if self.datum is None:
                self.datum = self.fix
                rospy.loginfo('datum of local waypoints: the first good fix, %.7f, %.7f'
                              % (msg.latitude, msg.longitude))

    def on_direction(self, msg):
        if msg.recovery.startswith('unreachable'):
            with self.lock:
                self.unreachable = (msg.header.stamp, msg.recovery)

    def on_timer(self, _event):
        self.publish_state()

    def publish_state(self):
        with self.lock:
            self.state.header.stamp = rospy.Time.now()
            self.state.header.frame_id = 'odom'
            self.pub.publish(self.state)
        self.goal_rate.tick()

    def set_state(self, **fields):
        with self.lock:
            for k, v in fields.items():
                setattr(self.state, k, v)
        self.publish_state()

    def finish(self, how, success, reason, reached):
        self.set_state(active=False, valid=False, direction=float('nan'), distance=float('nan'),
                       speed=0.0)
        result = FollowWaypointsResult(success=success, reason=reason, waypoints_reached=reached)
        (rospy.loginfo if success else rospy.logwarn)('mission: %s' % reason)
        how(result, reason)

    def wait_first_fix(self, speed):
        """Before any good fix has come: waits (robot still), saying so. False: preempted or
        shut down."""
        rate = rospy.Rate(self.rate, reset=True)
        while not rospy.is_shutdown():
            with self.lock:
                if self.fix is not None:
                    return True
            if self.server.is_preempt_requested():
                self.finish(self.server.set_preempted, False, 'preempted', 0)
                return False
            rospy.logwarn_throttle(10.0, 'mission waits for a first good GPS fix on %s (the '
                                   'goal direction%s): robot stays still' % (
                                       rospy.resolve_name('gps/fix'),
                                       '' if self.datum is not None
                                       else ', the datum of local waypoints'))
            self.set_state(active=True, valid=False, waypoint_index=0, speed=speed,
                           direction=float('nan'), distance=float('nan'))
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                return False
        return False

    def execute(self, goal):
        try:
            entries = []
            for wp in goal.waypoints:
                entries.append((FRAMES.get(wp.frame, 'frame %d' % wp.frame), wp.latitude,
                                wp.longitude, wp.east, wp.north))
            radius, speed = check_radius_and_speed(goal.proximity_radius, goal.speed,
                                                   self.default_radius, 0.0, self.v_max)
            with self.lock:
                datum = self.datum
            # Checked now, with any datum when the first fix has yet to give it.
            mission = Mission(resolve_waypoints(entries, datum or Geo(0.0, 0.0)), radius)
        except MissionError as err:
            self.finish(self.server.set_aborted, False, 'rejected: %s' % err, 0)
            return
        rospy.loginfo('mission: %d waypoints, proximity %.1f m' % (len(mission.waypoints), radius))
        if not self.wait_first_fix(speed):
            return
        if datum is None:  # local waypoints from the first fix's datum
            with self.lock:
                mission = Mission(resolve_waypoints(entries, self.datum), radius)
        start = rospy.Time.now()
        last_fix_seen = start
        progress = ProgressMonitor(self.no_progress_timeout, self.no_progress_distance)
        self.set_state(active=True, valid=False, waypoint_index=0, speed=speed)
        rate = rospy.Rate(self.rate, reset=True)
        total = len(mission.waypoints)
        while not rospy.is_shutdown():
            now = rospy.Time.now()
            if self.server.is_preempt_requested():
                self.finish(self.server.set_preempted, False, 'preempted', mission.index)
                return
            if self.mission_timeout > 0 and (now - start).to_sec() > self.mission_timeout:
                self.finish(self.server.set_aborted, False, 'timeout', mission.index)
                return
            with self.lock:
                fix, fix_rx = self.fix, self.fix_rx
                unreachable = self.unreachable
            if unreachable is not None and unreachable[0] >= start:
                # The reactive navigator's recovery chain is exhausted (README, "Recovery").
                self.finish(self.server.set_aborted, False, unreachable[1], mission.index)
                return
            fresh = fix is not None and (now - fix_rx).to_sec() <= self.fix_timeout
            if fresh:
                last_fix_seen = now
                distance, direction = mission.update(fix)
                if mission.finished:
                    self.finish(self.server.set_succeeded, True, 'all_reached', total)
                    return
                idle = progress.update(now.to_sec(), mission.index, distance)
                if idle is not None:
                    self.finish(self.server.set_aborted, False,
                                'stuck: no progress toward waypoint %d for %.0f s (best %.1f m)'
                                % (mission.index + 1, idle, progress.best), mission.index)
                    return
                self.set_state(active=True, valid=True, waypoint_index=mission.index,
                               direction=direction, distance=distance)
            else:
                if (now - last_fix_seen).to_sec() > self.gps_timeout:
                    self.finish(self.server.set_aborted, False, 'no_gps', mission.index)
                    return
                # No fix: no goal direction, no motion.
                self.set_state(active=True, valid=False, direction=float('nan'),
                               distance=float('nan'))
            self.server.publish_feedback(FollowWaypointsFeedback(
                current_index=mission.index, waypoints_total=total,
                distance=mission.distance if fresh else float('nan'),
                goal_direction=mission.direction if fresh else float('nan')))
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                return


def main():
    rospy.init_node('waypoint_navigator')
    try:
        WaypointNavigator()
    except (KeyError, ValueError) as err:
        rospy.logfatal('waypoint_navigator: bad or missing parameter %s (navigation.launch '
                       'loads config/navigation.yaml and robot.yaml)' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
