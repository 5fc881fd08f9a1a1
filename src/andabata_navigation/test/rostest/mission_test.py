#!/usr/bin/env python3
"""waypoint_navigator: bad missions are rejected naming the entry and nothing moves; a good
mission reaches its waypoints from gps/fix; a lost or an impossible fix aborts with no_gps; goals
on move_base_simple/goal (any frame TF knows) and gps_goal drive it, goals it cannot place are
refused with the reason."""
import math
import os
import sys
import unittest

import actionlib
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import NavSatFix, NavSatStatus

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from sim_harness import SimRobot, wait_for, wait_sim  # noqa: E402

from andabata_msgs.msg import (FollowWaypointsAction, FollowWaypointsGoal,  # noqa: E402
                               NavigationGoal, Waypoint)
from andabata_navigation.waypoints import Geo, local_to_geo  # noqa: E402


def local(east, north):
    return Waypoint(frame=Waypoint.FRAME_LOCAL, east=east, north=north)


def geo(lat, lon):
    return Waypoint(frame=Waypoint.FRAME_GEOGRAPHIC, latitude=lat, longitude=lon)


class Missions(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.datum = Geo(rospy.get_param('/waypoint_navigator/datum_latitude'),
                        rospy.get_param('/waypoint_navigator/datum_longitude'))
        cls.cmds, cls.goals, cls.feedback = [], [], []
        rospy.Subscriber('cmd_vel', Twist, cls.cmds.append)
        rospy.Subscriber('navigation_goal', NavigationGoal, cls.goals.append)
        cls.fix_pub = rospy.Publisher('gps/fix', NavSatFix, queue_size=5)
        cls.pose_goal_pub = rospy.Publisher('move_base_simple/goal', PoseStamped, queue_size=1)
        cls.geo_goal_pub = rospy.Publisher('gps_goal', NavSatFix, queue_size=1)
        cls.log = []
        rospy.Subscriber('/rosout', Log, lambda m: cls.log.append(m.msg))
        cls.position = (0.0, 0.0)   # local metres of the published fix, None = no fix
        cls.impossible = False      # publish a latitude of 91 deg with status FIX instead
        cls.robot = SimRobot(speed=4.0)
        cls.robot.hooks.append(cls.publish_fix)
        cls.robot.start()
        cls.client = actionlib.SimpleActionClient('follow_waypoints', FollowWaypointsAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), 'no follow_waypoints server'

    @classmethod
    def publish_fix(cls, now):
        if cls.position is not None and int(round(now.to_sec() * 100)) % 20 == 0:
            g = local_to_geo(cls.datum, *cls.position)
            if cls.impossible:
                g = Geo(91.0, g.longitude)
            cls.fix_pub.publish(NavSatFix(header=rospy.Header(stamp=now),
                                          status=NavSatStatus(status=NavSatStatus.STATUS_FIX),
                                          latitude=g.latitude, longitude=g.longitude))

    def run_goal(self, goal, wall_timeout=60.0):
        del self.feedback[:]
        self.client.send_goal(goal, feedback_cb=self.feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(0)) or
                        wait_for(lambda: self.client.get_result() is not None, wall_timeout))
        return self.client.get_result()

    def assertRejected(self, goal, text):
        del self.goals[:]
        del self.cmds[:]
        result = self.run_goal(goal)
        self.assertFalse(result.success)
        self.assertTrue(result.reason.startswith('rejected: '), result.reason)
        self.assertIn(text, result.reason)
        self.assertEqual(result.waypoints_reached, 0)
        wait_for(lambda: len(self.goals) > 3)
        self.assertFalse(any(g.active for g in self.goals), 'a rejected mission became active')
        self.assertTrue(all(c.linear.x == 0.0 and c.angular.z == 0.0 for c in self.cmds))

    def test_1_bad_missions_are_rejected(self):
        self.__class__.position = (0.0, 0.0)
        self.assertRejected(FollowWaypointsGoal(waypoints=[local(5, 5), geo(120.0, 3.0)]),
                            'waypoint 2: latitude 120')
        self.assertRejected(FollowWaypointsGoal(waypoints=[]), 'empty waypoint list')
        self.assertRejected(FollowWaypointsGoal(waypoints=[local(5, 5)], proximity_radius=-1.0),
                            'proximity_radius -1')
        self.assertRejected(FollowWaypointsGoal(waypoints=[local(5, float('nan'))]),
                            'waypoint 1: east/north must be finite')
        self.assertRejected(FollowWaypointsGoal(waypoints=[Waypoint(frame=7)]),
                            'waypoint 1: unknown frame')
        self.assertRejected(FollowWaypointsGoal(waypoints=[local(5, 5)], speed=2.0),
                            'exceeds v_max')

    def test_2_good_mission_reaches_all_waypoints(self):
        self.__class__.position = (0.0, 0.0)
        self.client.send_goal(FollowWaypointsGoal(waypoints=[local(0.0, 10.0), local(10.0, 10.0)]),
                              feedback_cb=self.feedback.append)
        self.assertTrue(wait_for(lambda: len(self.feedback) >= 3))
        fb = self.feedback[-1]
        self.assertEqual((fb.current_index, fb.waypoints_total), (0, 2))
        self.assertAlmostEqual(fb.distance, 10.0, delta=0.01)
        self.assertAlmostEqual(fb.goal_direction, math.pi / 2, delta=1e-3)
        self.assertTrue(wait_for(lambda: self.goals and self.goals[-1].active
                                 and self.goals[-1].valid))
        self.__class__.position = (0.5, 8.0)          # within 3 m of waypoint 1
        self.assertTrue(wait_for(lambda: self.feedback[-1].current_index == 1))
        self.__class__.position = (9.0, 9.0)          # within 3 m of waypoint 2
        self.assertTrue(wait_for(lambda: self.client.get_result() is not None))
        result = self.client.get_result()
        self.assertTrue(result.success)
        self.assertEqual((result.reason, result.waypoints_reached), ('all_reached', 2))
        self.assertTrue(wait_for(lambda: not self.goals[-1].active))

    def test_3_lost_fix_stops_then_aborts(self):
        self.__class__.position = None                 # GPS silent from now on
        wait_sim(self.robot, rospy.get_param('/waypoint_navigator/fix_timeout') + 0.5)
        del self.goals[:]
        result = self.run_goal(FollowWaypointsGoal(waypoints=[local(0.0, 10.0)]))
        self.assertEqual(result.reason, 'no_gps')
        self.assertFalse(result.success)
        self.assertFalse(any(g.active and g.valid for g in self.goals),
                         'a goal direction without a GPS fix')
        self.__class__.position = (0.0, 0.0)

    def test_4_impossible_fix_reaches_nothing(self):
        # Fuzzing found it: a latitude of 91 deg with status FIX gave a NaN distance, and the
        # mission ended all_reached with the robot 39 m from its waypoint.
        self.__class__.impossible = True
        del self.goals[:]
        result = self.run_goal(FollowWaypointsGoal(waypoints=[local(0.0, 10.0),
                                                              local(10.0, 10.0)]))
        self.__class__.impossible = False
        self.assertEqual((result.reason, result.waypoints_reached), ('no_gps', 0))
        self.assertFalse(any(g.active and g.valid for g in self.goals),
                         'a goal direction from an impossible fix')

    def steered_to(self, direction, distance):
        """navigation_goal says active, valid, toward direction [rad] at distance [m]."""
        def ok():
            g = self.goals[-1] if self.goals else None
            return (g is not None and g.active and g.valid
                    and abs(math.remainder(g.direction - direction, 2 * math.pi)) < 0.02
                    and abs(g.distance - distance) < 0.05)
        return wait_for(ok)

    def refused(self, text):
        return wait_for(lambda: any('refused' in m and text in m for m in self.log))

    def test_5_topic_goals(self):
        self.__class__.position = (0.0, 0.0)
        wait_sim(self.robot, 1.0)
        for frame, (x, y), direction, distance in [('odom', (0.0, 10.0), math.pi / 2, 10.0),
                                                   ('base_link', (8.0, 0.0), 0.0, 8.0)]:
            del self.goals[:]
            goal = PoseStamped()
            goal.header.frame_id = frame
            goal.pose.position.x, goal.pose.position.y = x, y
            goal.pose.orientation.w = 1.0
            self.pose_goal_pub.publish(goal)
            self.assertTrue(self.steered_to(direction, distance), '%s goal: %s' % (
                frame, self.goals[-1] if self.goals else 'no navigation_goal'))
        # A frame TF cannot resolve: refused by name, the running goal goes on.
        goal = PoseStamped()
        goal.header.frame_id = 'no_such_frame'
        goal.pose.orientation.w = 1.0
        self.pose_goal_pub.publish(goal)
        self.assertTrue(self.refused("'no_such_frame'"), self.log[-5:])
        self.assertTrue(self.steered_to(0.0, 8.0))
        g = local_to_geo(self.datum, -6.0, 0.0)
        self.geo_goal_pub.publish(NavSatFix(status=NavSatStatus(status=NavSatStatus.STATUS_FIX),
                                            latitude=g.latitude, longitude=g.longitude))
        self.assertTrue(self.steered_to(math.pi, 6.0))
        self.geo_goal_pub.publish(NavSatFix(
            status=NavSatStatus(status=NavSatStatus.STATUS_NO_FIX), latitude=g.latitude,
            longitude=g.longitude))
        self.assertTrue(self.refused('NO_FIX'), self.log[-5:])
        self.client.cancel_all_goals()
        self.assertTrue(wait_for(lambda: self.goals and not self.goals[-1].active))


if __name__ == '__main__':
    rospy.init_node('mission_test')
    rostest.rosrun('andabata_navigation', 'missions', Missions)
