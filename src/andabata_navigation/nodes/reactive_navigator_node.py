#!/usr/bin/env python3
"""reactive_navigator: points/classified + odom + navigation_goal -> traversability_map,
motion_direction and traversability_markers (paper section 4.2 and Fig. 6).

Map 0 of a scan is built as soon as its classified cloud arrives, maps 1 and 2 each ~t_d later,
every one centred at the robot's position (odom) at that moment.
"""
import math
import sys
import threading

import diagnostic_updater
import numpy as np
import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from dynamic_reconfigure.server import Server
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from andabata_msgs.cloud_arrays import CloudLayoutError, classified_points
from andabata_msgs.msg import MotionDirection, NavigationGoal, PolarTraversabilityMap
from andabata_msgs.node_diagnostics import NodeDiagnostics
from andabata_navigation.cfg import NavigatorConfig
from andabata_navigation.direction import DirectionChooser, DirectionParams
from andabata_navigation.footprint import (FootprintError, circumradius, footprint_param,
                                           half_width, sensor_height)
from andabata_navigation.input_checks import (frame_problem, goal_problem, label_problem,
                                              pose_problem, stamp_problem)
from andabata_navigation.obstacle_memory import ObstacleMemory
from andabata_navigation.odometry import euler_from_quaternion
from andabata_navigation.polar_map import PolarMapBuilder, cell_corners, paper_radii
from andabata_navigation.recovery import (REVERSE, TURN, Command, RecoveryChain,
                                          RecoveryParams)
from andabata_navigation.route import RouteParams, RoutePlanner
from andabata_navigation.schedule import MapSchedule
from andabata_navigation.swept_arc import SweptArc, SweptArcParams

CELL_COLOURS = {PolarTraversabilityMap.EMPTY: (1.0, 1.0, 1.0, 0.15),
                PolarTraversabilityMap.TRAVERSABLE: (0.1, 0.8, 0.1, 0.6),
                PolarTraversabilityMap.NONTRAVERSABLE: (0.9, 0.1, 0.1, 0.7),
                PolarTraversabilityMap.INDEFINITE: (0.5, 0.5, 0.5, 0.6)}


class Scan:
    def __init__(self, scan_id, stamp, points, labels, previous=None):
        self.scan_id, self.stamp, self.points, self.labels = scan_id, stamp, points, labels
        # (points, labels) of the scan before: fills the cells this one did not see
        self.previous = previous


class ReactiveNavigator:

    def __init__(self):
        gp = lambda k: rospy.get_param('~' + k)  # noqa: E731 - required private parameter
        try:
            self.footprint = footprint_param(gp('footprint'),
                                             lambda: rospy.get_param('robot_description'))
        except FootprintError as err:
            raise ValueError('~footprint: %s' % err)
        sensor_frame = str(gp('sensor_frame'))
        try:
            height = sensor_height(
                rospy.get_param('robot_description') if sensor_frame else '', sensor_frame)
        except FootprintError as err:
            raise ValueError('~sensor_frame: %s' % err)
        route = RouteParams.from_dict(gp('route'))
        # The route remembers obstacle points farther out than the footprint rule needs.
        self.route_range = route.range if route.enabled else 0.0
        self.builder = PolarMapBuilder(
            paper_radii(float(gp('tau')), int(gp('num_radii')), float(gp('max_radius'))),
            int(gp('num_sectors')), float(gp('nontraversable_fraction')),
            float(gp('traversable_fraction')), float(gp('overhang_height')),
            float(gp('step_height')), max(float(gp('clearance_reach')), self.route_range),
            height)
        padding = float(gp('footprint_padding'))
        self.route = RoutePlanner(route, half_width(self.footprint) + padding,
                                  circumradius(self.footprint) + padding) \
            if route.enabled else None
        self.route_reason = None
        self.params = rospy.get_param('~')   # on_reconfigure lays the live values over these
        self.arc, self.v_sp = self.arc_params(gp('swept_arc'))
        self.chooser = self.make_chooser(self.params)
        self.recovery = RecoveryChain(RecoveryParams.from_dict(gp('recovery')))
        self.command = Command()
        self.fill_from_previous = bool(gp('fill_from_previous_scan'))
        self.memory = ObstacleMemory.from_dict(gp('obstacle_memory'))
        self.last_scan = None
        self.schedule = MapSchedule(float(gp('t_d')), int(gp('maps_per_scan')))
        self.goal_timeout = float(gp('goal_timeout'))
        self.frame_id = rospy.get_param('~frame_id')
        self.max_ahead = float(gp('max_ahead'))
        self.corners = cell_corners(self.builder.radii, self.builder.num_sectors, steps=2)
        self.lock = threading.RLock()
        self.scan_count = 0
        self.odom = None
        self.goal = None
        self.goal_rx = None
        self.previous = None
        self.last_direction = None   # the newest motion_direction sent
        # before any callback can tick a rate
        d = gp('diagnostics')
        self.diag = NodeDiagnostics()  # publishes every ~diagnostic_period (1 s)
        self.map_rate = diagnostic_updater.HeaderlessTopicDiagnostic(
            'traversability_map', self.diag, diagnostic_updater.FrequencyStatusParam(
                {'min': float(d['rate'][0]), 'max': float(d['rate'][1])}, 0.1, int(d['window'])))
        self.pub_map = rospy.Publisher('traversability_map', PolarTraversabilityMap, queue_size=5)
        self.pub_dir = rospy.Publisher('motion_direction', MotionDirection, queue_size=5)
        self.pub_markers = rospy.Publisher('traversability_markers', MarkerArray, queue_size=2)
        self.dyn = Server(NavigatorConfig, self.on_reconfigure)
        rospy.Subscriber('odom', Odometry, self.on_odom, queue_size=5, tcp_nodelay=True)
        rospy.Subscriber('navigation_goal', NavigationGoal, self.on_goal, queue_size=5)
        rospy.Subscriber('points/classified', PointCloud2, self.on_cloud, queue_size=1,
                         buff_size=2 ** 24)
        self.timer = rospy.Timer(rospy.Duration(0.02), self.on_timer, reset=True)
        self.diag.add('direction', self.diagnose)

    def diagnose(self, stat):
        with self.lock:
            d, goal = self.last_direction, self.goal_direction(rospy.Time.now()) is not None
        if d is None:
            stat.summary(DiagnosticStatus.OK, 'no map yet')
            return
        if d.recovery.startswith('unreachable'):
            stat.summary(DiagnosticStatus.ERROR, d.recovery)
        elif d.recovery:
            stat.summary(DiagnosticStatus.WARN, 'recovery step %s' % d.recovery)
        elif goal and not d.valid:
            stat.summary(DiagnosticStatus.WARN, 'no admissible sector')
        else:
            stat.summary(DiagnosticStatus.OK, 'driving' if goal else 'no goal')
        stat.add('direction [rad]', '%.3f' % d.direction)
        stat.add('valid', d.valid)
        stat.add('mode', {MotionDirection.DRIVE: 'drive', MotionDirection.TURN: 'turn',
                          MotionDirection.REVERSE: 'reverse'}.get(d.mode, d.mode))
        stat.add('scan', d.scan_id)

    @staticmethod
    def arc_params(cfg):
        """(SweptArc arguments or None when disabled, steering's v_sp [m/s]) from
        ~swept_arc and steering's own parameters (v_sp, g, slow_turns: one fact in one place)."""
        if not cfg['enabled']:
            return None, 0.0
        steering = str(cfg['steering']).rstrip('/') + '/'
        args = (float(rospy.get_param('robot/y_icr')), float(rospy.get_param('robot/v_max')),
                float(cfg['horizon']), float(cfg['step']), float(rospy.get_param(steering + 'g')),
                bool(rospy.get_param(steering + 'slow_turns')), float(cfg['resolution']))
        return args, float(rospy.get_param(steering + 'v_sp'))

    def make_chooser(self, params):
        """The chooser of reactive_navigator's parameters params (a mapping)."""
        direction = DirectionParams.from_dict(params, self.footprint)
        arc = None
        if self.arc is not None:
            y_icr, v_max, horizon, step, g, slow_turns, resolution = self.arc
            arc = SweptArc(self.footprint, y_icr, v_max, SweptArcParams(
                horizon, step, float(params['footprint_padding']), g, slow_turns, resolution))
        return DirectionChooser(direction, self.builder.radii, arc)

    def on_reconfigure(self, config, _level):
        with self.lock:
            try:
                self.chooser = self.make_chooser(dict(self.params, **config))
                if config.step_height < config.overhang_height:
                    self.builder.step_height = config.step_height
                    self.builder.overhang_height = config.overhang_height
                self.builder.obstacle_range = min(max(config.clearance_reach,
                                                      self.route_range),
                                                  float(self.builder.radii[-1]))
            except ValueError as err:
                rospy.logerr('reactive_navigator: reconfigure rejected: %s' % err)
            self.schedule.t_d = config.t_d
        return config

    def dropped(self, topic, *problems):
        """True, with a throttled error naming them, when any of problems ('' = none) is one."""
        problems = [p for p in problems if p]
        if problems:
            rospy.logerr_throttle_identical(5.0, '%s dropped: %s' % (topic, '; '.join(problems)))
        return bool(problems)

    def stamp_problem(self, msg, zero_ok=True):
        return stamp_problem(msg.header.stamp.to_sec(), rospy.Time.now().to_sec(),
                             self.max_ahead, zero_ok)

    def on_odom(self, msg):
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        if self.dropped('odom', frame_problem(msg.header.frame_id, self.frame_id)
                        or pose_problem((p.x, p.y, p.z), (q.x, q.y, q.z, q.w)),
                        self.stamp_problem(msg)):
            return
        with self.lock:
            self.odom = msg

    def on_goal(self, msg):
        if self.dropped('navigation_goal', goal_problem(
                msg.active, msg.valid, msg.direction, msg.distance, msg.speed),
                self.stamp_problem(msg)):
            return
        with self.lock:
            self.goal, self.goal_rx = msg, rospy.Time.now()
            if not msg.active and (self.recovery.history or self.recovery.unreachable):
                self.recovery.reset_mission()   # the next mission starts the chain afresh
                self.command = Command()

    def on_cloud(self, msg):
        if self.dropped('points/classified', frame_problem(msg.header.frame_id, self.frame_id),
                        self.stamp_problem(msg, zero_ok=False)):
            return
        try:
            points, labels = classified_points(msg)
            problem = label_problem(labels)
        except CloudLayoutError as err:
            problem = str(err)
        if self.dropped('points/classified', problem):
            return
        with self.lock:
            self.scan_count += 1
            previous = None
            if self.fill_from_previous and self.last_scan is not None:
                previous = (self.last_scan.points, self.last_scan.labels)
            self.last_scan = Scan(self.scan_count, msg.header.stamp, points, labels, previous)
            self.schedule.new_scan(self.last_scan, rospy.Time.now().to_sec())
            self.step()   # map 0 right away: the simulator's synchronous mode waits for it

    def on_timer(self, _event):
        with self.lock:
            self.step()

    def goal_direction(self, now):
        g = self.goal
        if (g is None or not (g.active and g.valid) or not math.isfinite(g.direction)
                or (now - self.goal_rx).to_sec() > self.goal_timeout):
            return None
        return g.direction

    def step(self):
        now = rospy.Time.now()
        due = self.schedule.due(now.to_sec())
        if due is None:
            return
        if self.odom is None:
            rospy.logwarn_throttle(5.0, 'map due but no odom yet: waiting')
            return
        scan, index = due
        pos = self.odom.pose.pose.position
        q = self.odom.pose.pose.orientation
        heading = euler_from_quaternion(q.x, q.y, q.z, q.w)[2]
        grid = self.builder.build(scan.points, scan.labels, (pos.x, pos.y, pos.z),
                                  scan.previous)
        goal = self.goal_direction(now)
        # G and the recovery chain aim at the route's carrot; goal_direction stays the goal's
        target, reach = (goal, math.inf) if self.route is None else \
            self.route_carrot(scan, now, pos, grid.obstacles, goal)
        band = self.route.params.carrot_band if self.route is not None else 0.0
        grid.obstacles = self.memory.recall(scan.scan_id, scan.stamp.to_sec(), now.to_sec(),
                                            (pos.x, pos.y), grid.obstacles)
        previous = heading if self.previous is None else self.previous
        cmd = self.command
        if goal is None:
            # Without a goal the map is still evaluated (for display) toward the heading, but
            # the direction is not valid: no goal direction, no motion.
            choice = self.chooser.choose(grid.labels, heading, heading, previous, grid.ground,
                                         grid.obstacles)
            valid, mode, direction, step = False, MotionDirection.DRIVE, choice.direction, ''
        else:
            speed = self.goal.speed if self.goal.speed > 0.0 else self.v_sp
            choice = self.chooser.choose(grid.labels, target, heading, previous, grid.ground,
                                         grid.obstacles, cmd.goal_weight, cmd.exclude_side,
                                         speed, reach, band)
            cmd = self.recovery.update(now.to_sec(), pos.x, pos.y, heading, target,
                                       self.goal.distance, self.goal.waypoint_index,
                                       choice.valid, choice.direction,
                                       not self.chooser.tight(grid.obstacles))
            if cmd.goal_weight != self.command.goal_weight or \
                    cmd.exclude_side != self.command.exclude_side:
                choice = self.chooser.choose(grid.labels, target, heading, previous,
                                             grid.ground, grid.obstacles, cmd.goal_weight,
                                             cmd.exclude_side, speed, reach, band)
            if cmd.step != self.command.step or cmd.unreachable != self.command.unreachable:
                why = [h[1] for h in self.recovery.history[-3:] if h[1] != 'step']
                (rospy.logwarn if cmd.step or cmd.unreachable else rospy.loginfo)(
                    'reactive_navigator: %s' % (cmd.unreachable or (
                        'recovery step %s (%s)' % (cmd.step, why[-1] if why else '')
                        if cmd.step else 'recovery step over: driving')))
            self.command = cmd
            step = cmd.unreachable or cmd.step
            if cmd.unreachable:
                valid, mode, direction = False, MotionDirection.DRIVE, previous
            elif cmd.mode in (TURN, REVERSE):
                valid, direction = True, cmd.direction
                mode = MotionDirection.TURN if cmd.mode == TURN else MotionDirection.REVERSE
            else:
                valid, mode, direction = choice.valid, MotionDirection.DRIVE, choice.direction
        if valid and mode == MotionDirection.DRIVE:
            self.previous = direction
        self.schedule.done(now.to_sec())
        self.publish(now, scan, index, pos, grid, choice, valid, goal, heading, previous,
                     mode, direction, step)

    def route_carrot(self, scan, now, pos, obstacles, goal):
        """(bearing [rad] to the route's carrot in place of the goal's (None: no goal), its
        reach [m]: route.Route); remembers the map's obstacle points first."""
        self.route.remember(scan.scan_id, scan.stamp.to_sec(), now.to_sec(), (pos.x, pos.y),
                            obstacles)
        if goal is None or not math.isfinite(self.goal.distance):
            return goal, math.inf
        d = self.goal.distance
        route = self.route.plan((pos.x, pos.y), (pos.x + d * math.cos(goal),
                                                 pos.y + d * math.sin(goal)))
        if route.reason != self.route_reason:
            (rospy.logwarn if route.reason else rospy.loginfo)(
                'reactive_navigator: %s' % (route.reason or 'route found: following its carrot'))
            self.route_reason = route.reason
        return route.bearing, route.reach

    def publish(self, now, scan, index, pos, grid, choice, valid, goal, heading, previous,
                mode, direction, step):
        m = PolarTraversabilityMap()
        m.header.stamp, m.header.frame_id = now, self.frame_id
        m.scan_id, m.map_index, m.scan_stamp = scan.scan_id, index, scan.stamp
        m.center = Point(pos.x, pos.y, pos.z)
        m.num_sectors, m.sector_width = grid.num_sectors, grid.sector_width
        m.radii = grid.radii.tolist()
        m.labels = grid.labels.astype(np.uint8).ravel().tobytes()
        m.point_counts = grid.point_counts.ravel().tolist()
        m.traversable_counts = grid.traversable_counts.ravel().tolist()
        m.nontraversable_counts = grid.nontraversable_counts.ravel().tolist()
        d = MotionDirection()
        d.header = m.header
        d.scan_id, d.map_index, d.valid = scan.scan_id, index, valid
        d.sector = choice.sector if valid and mode == MotionDirection.DRIVE else -1
        d.mode, d.recovery = mode, step
        d.direction = direction if valid else previous
        d.goal_direction = float('nan') if goal is None else goal
        d.heading, d.previous_direction = heading, previous
        d.g, d.t, d.j = choice.g.tolist(), choice.t.tolist(), choice.j.tolist()
        d.n = np.minimum(choice.n, 255).astype(np.uint8).tobytes()
        self.pub_map.publish(m)
        self.pub_dir.publish(d)
        self.map_rate.tick()
        self.last_direction = d
        if self.pub_markers.get_num_connections() > 0:
            self.pub_markers.publish(self.markers(m.header, pos, grid, d))

    def markers(self, header, pos, grid, d):
        cells = Marker(header=header, ns='polar_map', id=0, type=Marker.TRIANGLE_LIST,
                       action=Marker.ADD)
        cells.pose.orientation.w = 1.0
        cells.scale.x = cells.scale.y = cells.scale.z = 1.0
        # Each cell outline is inner arc (3 vertices) + outer arc reversed (3): two quads.
        c = self.corners + np.array([pos.x, pos.y])
        quads = [(0, 1, 4, 5), (1, 2, 3, 4)]
        tri = np.concatenate([c[:, :, [a, b, cc, a, cc, dd]] for a, b, cc, dd in quads], axis=2)
        z = pos.z + 0.05
        cells.points = [Point(x, y, z) for x, y in tri.reshape(-1, 2)]
        colours = [ColorRGBA(*CELL_COLOURS[int(lab)]) for lab in grid.labels.ravel()]
        per_cell = tri.shape[2]
        cells.colors = [col for col in colours for _ in range(per_cell)]
        out = MarkerArray(markers=[cells])
        for k, (angle, rgba, show) in enumerate([(d.direction, (0.1, 0.3, 1.0, 1.0), d.valid),
                                                  (d.goal_direction, (1.0, 0.8, 0.0, 1.0),
                                                   math.isfinite(d.goal_direction))]):
            arrow = Marker(header=header, ns='direction', id=k, type=Marker.ARROW,
                           action=Marker.ADD if show else Marker.DELETE)
            arrow.pose.orientation.w = 1.0
            if show:
                start = Point(pos.x, pos.y, pos.z + 0.1)
                end = Point(pos.x + 3.0 * math.cos(angle), pos.y + 3.0 * math.sin(angle),
                            pos.z + 0.1)
                arrow.points = [start, end]
                arrow.scale.x, arrow.scale.y, arrow.scale.z = 0.08, 0.2, 0.2
                arrow.color = ColorRGBA(*rgba)
            out.markers.append(arrow)
        return out


def main():
    rospy.init_node('reactive_navigator')
    try:
        ReactiveNavigator()
    except (KeyError, ValueError) as err:
        rospy.logfatal('reactive_navigator: bad or missing parameter %s (navigation.launch '
                       'loads config/navigation.yaml)' % err)
        sys.exit(1)
    rospy.spin()


if __name__ == '__main__':
    main()
