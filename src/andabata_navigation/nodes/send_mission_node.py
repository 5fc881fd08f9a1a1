#!/usr/bin/env python3
"""send_mission: sends a mission file to waypoint_navigator and waits for the result.

  rosrun andabata_navigation send_mission_node.py MISSION.yaml [--server follow_waypoints]

The file: waypoints: [{east: E, north: N} | {latitude: LAT, longitude: LON}, ...], optional
proximity_radius [m] and speed [m/s]. Local waypoints are metres from the navigator's datum
parameter (normally the world file's datum). Exit code 0 when every waypoint was reached.
"""
import argparse
import math
import sys

import actionlib
import rospy
import yaml

from andabata_msgs.msg import FollowWaypointsAction, FollowWaypointsGoal, Waypoint
from andabata_navigation.waypoints import MissionError, parse_mission_file


def goal_from_file(path):
    with open(path) as f:
        entries, radius, speed, ignored = parse_mission_file(yaml.safe_load(f))
    if ignored:
        print('send_mission: %s: ignoring keys %s (not for the navigator)'
              % (path, ', '.join(ignored)), file=sys.stderr)
    wps = []
    for frame, lat, lon, east, north in entries:
        if frame == 'geo':
            wps.append(Waypoint(frame=Waypoint.FRAME_GEOGRAPHIC, latitude=lat, longitude=lon))
        else:
            wps.append(Waypoint(frame=Waypoint.FRAME_LOCAL, east=east, north=north))
    return FollowWaypointsGoal(waypoints=wps, proximity_radius=radius, speed=speed)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('mission', help='mission YAML file')
    parser.add_argument('--server', default='follow_waypoints', help='action server name')
    parser.add_argument('--wait', type=float, default=30.0,
                        help='seconds to wait for the server [s]')
    args = parser.parse_args(rospy.myargv()[1:])
    try:
        goal = goal_from_file(args.mission)
    except (OSError, yaml.YAMLError, MissionError) as err:
        print('send_mission: %s: %s' % (args.mission, err), file=sys.stderr)
        return 2
    rospy.init_node('send_mission', anonymous=True)
    client = actionlib.SimpleActionClient(args.server, FollowWaypointsAction)
    if not client.wait_for_server(rospy.Duration(args.wait)):
        print('send_mission: no action server %r' % args.server, file=sys.stderr)
        return 3
    last = [rospy.Time(0)]

    def feedback(fb):
        if (rospy.Time.now() - last[0]).to_sec() >= 1.0:
            last[0] = rospy.Time.now()
            rospy.loginfo('waypoint %d/%d: %.1f m, goal direction %.0f deg'
                          % (fb.current_index + 1, fb.waypoints_total, fb.distance,
                             math.degrees(fb.goal_direction) if math.isfinite(fb.goal_direction)
                             else float('nan')))

    client.send_goal(goal, feedback_cb=feedback)
    done = []
    # Interrupting the client ends the mission: the robot must not drive on unattended.
    rospy.on_shutdown(lambda: done or client.cancel_goal())
    client.wait_for_result()
    done.append(True)
    result = client.get_result()
    if result is None:
        print('send_mission: no result', file=sys.stderr)
        return 1
    print('send_mission: %s (%d waypoints reached)' % (result.reason, result.waypoints_reached))
    return 0 if result.success else 1


if __name__ == '__main__':
    sys.exit(main())
