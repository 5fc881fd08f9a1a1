#!/usr/bin/env python3
"""Training only: drives the robot around a simulated world so the scans see varied terrain.

Publishes cmd_vel at 10 Hz: forward at ~speed with a slowly varying, seeded turn rate; when the
ground-truth pose shows the robot stuck (moved < 0.2 m in 4 s) it backs off and turns. Reads
ground_truth/odom, which only training tools may do."""
import math
import random

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry


def main():
    rospy.init_node('training_driver')
    rng = random.Random(int(rospy.get_param('~seed', 0)))
    speed = float(rospy.get_param('~speed', 0.4))  # m/s
    period = rng.uniform(8.0, 16.0)  # s, of the turn-rate oscillation
    phase = rng.uniform(0.0, 2.0 * math.pi)
    gain = rng.uniform(0.2, 0.5)  # rad/s
    pub = rospy.Publisher('cmd_vel', Twist, queue_size=1)
    pose = {}
    rospy.Subscriber('ground_truth/odom', Odometry, lambda m: pose.update(p=m.pose.pose.position))
    history = []
    backing_until = rospy.Time(0)
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        now = rospy.Time.now()
        cmd = Twist()
        if 'p' in pose:
            history.append((now, pose['p'].x, pose['p'].y))
            history = [h for h in history if (now - h[0]).to_sec() <= 4.0]
            if (now - history[0][0]).to_sec() > 3.5 and now > backing_until + rospy.Duration(4.0):
                moved = math.hypot(history[-1][1] - history[0][1], history[-1][2] - history[0][2])
                if moved < 0.2:
                    backing_until = now + rospy.Duration(2.5)
        if now < backing_until:
            cmd.linear.x, cmd.angular.z = -0.3, 0.8
        else:
            cmd.linear.x = speed
            cmd.angular.z = gain * math.sin(2.0 * math.pi * now.to_sec() / period + phase)
        pub.publish(cmd)
        try:
            rate.sleep()
        except rospy.ROSTimeMovedBackwardsException:
            pass
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
