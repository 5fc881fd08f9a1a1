#!/usr/bin/env python3
"""robot.launch without hardware: a live simulated mission is recorded, its sensor topics and
frames re-written to what real drivers publish (/hokuyo/scan in `hokuyo`, /android/imu and
/android/mag in `android`, /fix, /motor/joint_states with the motor controller's joint names), and the bag played through robot.launch
(robot_playback.test remaps them by its arguments; heading from the magnetometer).

Before the bag plays there is no datum and no fix: a mission with a local waypoint waits and
the robot stays still. Once it plays: the datum comes from the first fix, clouds are classified,
maps and directions come out, odom's heading follows the true one, and goals on
move_base_simple/goal are placed (base_link) or refused by name (a frame TF does not know).
"""
import math
import os
import subprocess
import sys
import tempfile
import time
import unittest

import actionlib
import rosbag
import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import PointCloud2

from andabata_msgs.msg import (FollowWaypointsAction, FollowWaypointsGoal, MotionDirection,
                               NavigationGoal, PolarTraversabilityMap, Waypoint)
from andabata_navigation.odometry import euler_from_quaternion

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mission_runs  # noqa: E402

TEST = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # test/: worlds, missions
WORLD = os.path.join(TEST, 'worlds', 'rock.yaml')
MISSION = os.path.join(TEST, 'missions', 'straight_10m.yaml')
# The simulator's topics and frames -> a Hokuyo, a phone, a GPS receiver, a motor controller.
TOPICS = {'scan': '/hokuyo/scan', 'imu/data': '/android/imu', 'imu/mag': '/android/mag',
          'gps/fix': '/fix', 'joint_states': '/motor/joint_states'}
FRAMES = {'laser_link': 'hokuyo', 'imu_link': 'android'}
JOINTS = {'laser_rotation': 'hokuyo_motor', 'front_left_wheel': 'motor_left_front',
          'rear_left_wheel': 'motor_left_rear', 'front_right_wheel': 'motor_right_front',
          'rear_right_wheel': 'motor_right_rear'}


def driver_bag(src, dst):
    """Re-writes the sensor topics of src as real drivers would publish them; returns the
    ground truth [(stamp [s], yaw [rad])]."""
    truth = []
    with rosbag.Bag(src) as bag_in, rosbag.Bag(dst, 'w') as bag_out:
        for topic, msg, t in bag_in.read_messages():
            topic = topic.lstrip('/')   # rosbag record keeps the names as it was given them
            if topic == 'ground_truth/odom':
                q = msg.pose.pose.orientation
                truth.append((msg.header.stamp.to_sec(),
                              euler_from_quaternion(q.x, q.y, q.z, q.w)[2]))
                continue
            if topic in TOPICS:
                msg.header.frame_id = FRAMES.get(msg.header.frame_id, msg.header.frame_id)
                if topic == 'joint_states':
                    msg.name = [JOINTS.get(n, n) for n in msg.name]
                bag_out.write(TOPICS[topic], msg, t)
    return truth


def wait_for(predicate, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not rospy.is_shutdown():
        if predicate():
            return True
        time.sleep(0.1)
    return bool(predicate())


class RobotPlayback(unittest.TestCase):

    def setUp(self):
        self.got = {k: [] for k in ('clouds', 'maps', 'directions', 'goals', 'cmds', 'odom',
                                    'log')}
        for topic, typ, key in [('points/classified', PointCloud2, 'clouds'),
                                ('traversability_map', PolarTraversabilityMap, 'maps'),
                                ('motion_direction', MotionDirection, 'directions'),
                                ('navigation_goal', NavigationGoal, 'goals'),
                                ('cmd_vel', Twist, 'cmds'), ('odom', Odometry, 'odom')]:
            rospy.Subscriber(topic, typ, self.got[key].append, queue_size=100)
        rospy.Subscriber('/rosout', Log, lambda m: self.got['log'].append(m.msg),
                         queue_size=100)
        self.pose_goal = rospy.Publisher('move_base_simple/goal', PoseStamped, queue_size=1,
                                         latch=True)

    def logged(self, text, timeout=30.0):
        return wait_for(lambda: any(text in m for m in self.got['log']), timeout)

    def send_pose_goal(self, frame, x, y):
        goal = PoseStamped()
        goal.header.frame_id, goal.header.stamp = frame, rospy.Time.now()
        goal.pose.position.x, goal.pose.position.y = x, y
        goal.pose.orientation.w = 1.0
        self.pose_goal.publish(goal)

    def test_a_driver_bag_through_robot_launch(self):
        live = tempfile.mkdtemp(prefix='andabata_robot_live_')
        code, _, text = mission_runs.run_mission(
            ['--world', WORLD, '--mission', MISSION, '--rtf', '0', '--sync', '--record',
             '--out', live])
        self.assertEqual(code, 0, 'live mission failed (%s)\n%s' % (live, text[-3000:]))
        bag = os.path.join(tempfile.mkdtemp(prefix='andabata_robot_bag_'), 'drivers.bag')
        truth = driver_bag(os.path.join(live, 'mission.bag'), bag)
        self.assertGreater(len(truth), 100)

        # No datum, no fix yet: the mission waits, says so, nothing moves.
        client = actionlib.SimpleActionClient('follow_waypoints', FollowWaypointsAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(120.0)))
        client.send_goal(FollowWaypointsGoal(waypoints=[
            Waypoint(frame=Waypoint.FRAME_LOCAL, east=20.0, north=0.0)]))
        self.assertTrue(self.logged('waits for a first good GPS fix on /fix'), self.got['log'])
        self.assertTrue(wait_for(lambda: self.got['goals'], 30.0))
        self.assertTrue(all(g.active and not g.valid for g in self.got['goals']))

        # The stack is up once the classifier (it may refit its forest) and the navigator publish.
        master = rosgraph.Master(rospy.get_name())
        self.assertTrue(wait_for(lambda: {'/points/classified', '/traversability_map'} <= {
            t for t, _ in master.getPublishedTopics('/')}, 180.0))
        play = subprocess.Popen(['rosbag', 'play', '--clock', '--rate', '0.5', bag],
                                stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        try:
            self.assertTrue(self.logged('datum of local waypoints: the first good fix', 60.0))
            # Until then the steering had no goal direction (the first map is seconds away).
            still = list(self.got['cmds'])
            self.assertTrue(wait_for(lambda: len(self.got['maps']) >= 6, 300.0),
                            '%d maps, %d clouds' % (len(self.got['maps']), len(self.got['clouds'])))
            self.assertTrue(wait_for(lambda: sum(
                math.isfinite(d.direction) for d in self.got['directions']) >= 3, 60.0))
            self.assertGreaterEqual(len(self.got['clouds']), 1)
            self.assertTrue(any(g.active and g.valid for g in self.got['goals']))

            # rviz's 2D Nav Goal, 10 m straight ahead of the robot: the goal direction is the
            # heading (the fix is quantised to 1 m, so within a few degrees).
            odom = self.got['odom'][-1]
            q = odom.pose.pose.orientation
            heading = euler_from_quaternion(q.x, q.y, q.z, q.w)[2]
            del self.got['goals'][:]
            self.send_pose_goal('base_link', 10.0, 0.0)
            self.assertTrue(self.logged("pose goal in 'base_link'"), self.got['log'][-10:])
            self.assertTrue(wait_for(lambda: any(
                g.valid and abs(math.remainder(g.direction - heading, 2 * math.pi)) < 0.3
                for g in self.got['goals']), 30.0), (heading, self.got['goals'][-3:]))
            self.send_pose_goal('no_such_frame', 1.0, 0.0)
            self.assertTrue(self.logged("refused: no transform from 'no_such_frame'"))
            play.wait(timeout=600)
        finally:
            if play.poll() is None:
                play.terminate()
                play.wait()
        client.cancel_all_goals()

        # Heading from the magnetometer (tilt-compensated) against the ground truth.
        errors = []
        for m in self.got['odom']:
            t = m.header.stamp.to_sec()
            near = min(truth, key=lambda s: abs(s[0] - t))
            if abs(near[0] - t) < 0.011:
                q = m.pose.pose.orientation
                yaw = euler_from_quaternion(q.x, q.y, q.z, q.w)[2]
                errors.append(abs(math.remainder(yaw - near[1], 2 * math.pi)))
        self.assertGreater(len(errors), 100)
        errors.sort()
        median = errors[len(errors) // 2]
        rospy.loginfo('robot_playback: %d clouds, %d maps, %d directions; heading error vs truth '
                      'median %.4f rad, p95 %.4f rad (%d odom)' % (
                          len(self.got['clouds']), len(self.got['maps']),
                          len(self.got['directions']), median,
                          errors[int(0.95 * len(errors))], len(errors)))
        self.assertLess(median, 0.05, 'median heading error [rad]')
        self.assertFalse(any(c.linear.x != 0.0 or c.angular.z != 0.0 for c in still),
                         'moved before the first fix')


if __name__ == '__main__':
    rospy.init_node('robot_playback_test')
    rostest.rosrun('andabata_bringup', 'robot_playback', RobotPlayback)
