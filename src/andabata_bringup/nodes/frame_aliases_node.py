#!/usr/bin/env python3
"""frame_aliases: identity static transforms from URDF links to the frames drivers stamp.

robot.launch starts it with ~aliases {urdf_link: driver_frame} (the pairs that differ): a Hokuyo
driver stamping `laser` instead of the URDF's `laser_link` then needs no edit of the URDF, and
every TF consumer (scan assembler, steering's near field) finds the driver's frame.
"""
import sys

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped


def main():
    rospy.init_node('frame_aliases')
    aliases = rospy.get_param('~aliases')
    if not isinstance(aliases, dict) or not all(
            isinstance(k, str) and isinstance(v, str) and k and v for k, v in aliases.items()):
        rospy.logfatal('frame_aliases: ~aliases must map URDF links to driver frames, got %r'
                       % (aliases,))
        sys.exit(1)
    transforms = []
    for link, frame in sorted(aliases.items()):
        if link == frame:
            continue
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id, t.child_frame_id = link, frame
        t.transform.rotation.w = 1.0
        transforms.append(t)
        rospy.loginfo('frame_aliases: %s is %s' % (frame, link))
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    if transforms:
        broadcaster.sendTransform(transforms)
    rospy.spin()


if __name__ == '__main__':
    main()
