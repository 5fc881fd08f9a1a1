#!/usr/bin/env python3
"""A synthetic spinning 2D scanner over flat ground z = 0, for the scan_assembler rostests.

Publishes scan (1081 beams, 270 deg, per-beam time_increment), joint_states (laser_rotation),
TF base_link -> laser_link (spinning) and, unless ~publish_odom_tf is false, odom -> base_link
(robot tilted by ~roll). Ranges are ray-cast with each beam's own pose, as a real scanner sees
them; with ~labels, ground_truth/scan_labels with the scan's stamp (every return TRAVERSABLE).
~real_time_factor > 0: publishes /clock itself, that much faster than wall time (use_sim_time);
~odom_tf_delay [s of wall time]: odom -> base_link only that long after its stamp came due (a
late odometry node on a loaded machine). Bad input on request: ~puddle [x, y, radius] (m, odom)
swallows the beams that hit it (+Inf); ~bad_scans: every 7th scan has 10 ranges too few for its
angles, every 13th a NaN time_increment, every 5th 20 NaN ranges (erroneous beams); ~stall
[start, duration] (s since the first scan): the spinning joint stands still meanwhile."""
import collections
import math
import time

import numpy as np
import rospy
import tf2_ros
from andabata_msgs.msg import PointLabel, ScanLabels
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, LaserScan

HEIGHT = 0.73  # m, optical centre above base_link (flat ground)
BEAMS = 1081


def quat_about(axis, angle):
    s = math.sin(angle / 2.0)
    return np.array([axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2.0)])


def quat_mul(a, b):
    x1, y1, z1, w1 = a
    x2, y2, z2, w2 = b
    return np.array([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])


def rot(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def transform(parent, child, stamp, xyz, q):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = xyz
    (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
     t.transform.rotation.w) = q
    return t


def main():
    rospy.init_node('synthetic_scanner')
    roll = rospy.get_param('~roll', math.radians(15.0))
    half_turn = rospy.get_param('~half_turn_period', 1.0)  # s
    publish_odom_tf = rospy.get_param('~publish_odom_tf', True)
    labels = rospy.get_param('~labels', False)
    rtf = rospy.get_param('~real_time_factor', 0.0)
    odom_tf_delay = rospy.get_param('~odom_tf_delay', 0.0)
    puddle = rospy.get_param('~puddle', None)
    bad_scans = rospy.get_param('~bad_scans', False)
    stall = rospy.get_param('~stall', None)
    clock_pub = rospy.Publisher('/clock', Clock, queue_size=10) if rtf > 0 else None
    late_odom = collections.deque()
    spin_rate = math.pi / half_turn
    time_increment = 0.025 / 1440.0
    laser_mount = quat_about((0, 1, 0), -math.pi / 2.0)  # laser x up, scanning plane vertical
    q_base = quat_about((1, 0, 0), roll)

    tf_pub = tf2_ros.TransformBroadcaster()
    scan_pub = rospy.Publisher('scan', LaserScan, queue_size=50)
    joint_pub = rospy.Publisher('joint_states', JointState, queue_size=50)
    label_pub = rospy.Publisher('ground_truth/scan_labels', ScanLabels, queue_size=50)
    angles = -0.75 * math.pi + np.arange(BEAMS) * (1.5 * math.pi / (BEAMS - 1))
    start = rospy.Time(1.0) if clock_pub else rospy.Time.now()
    rate = rospy.Rate(200) if not clock_pub else None
    last_scan = None
    n_scan = 0  # scans published
    k, wall0 = 0, time.monotonic()
    while not rospy.is_shutdown():
        if clock_pub:  # the same 5 ms steps as on wall time, rtf times as fast
            while k * 0.005 > (time.monotonic() - wall0) * rtf:
                time.sleep(0.001)
            now = start + rospy.Duration(0, k * 5000000)
            k += 1
            clock_pub.publish(Clock(clock=now))
        else:
            now = rospy.Time.now()
        t = (now - start).to_sec()
        t_spin = t
        if stall:  # the joint stands still from stall[0] for stall[1] seconds
            t_spin = t if t < stall[0] else max(stall[0], t - stall[1])
        spin = spin_rate * t_spin
        tfs = [transform('base_link', 'laser_link', now, (0.0, 0.0, HEIGHT),
                         quat_mul(quat_about((0, 0, 1), spin), laser_mount))]
        if publish_odom_tf:
            late_odom.append((time.monotonic() + odom_tf_delay,
                              transform('odom', 'base_link', now, (0.0, 0.0, 0.0), q_base)))
            while late_odom and late_odom[0][0] <= time.monotonic():
                tfs.append(late_odom.popleft()[1])
        tf_pub.sendTransform(tfs)
        joint_pub.publish(JointState(header=rospy.Header(stamp=now), name=['laser_rotation'],
                                     position=[math.remainder(spin, 2 * math.pi)]))
        if last_scan is None or (now - last_scan).to_sec() >= 0.025:
            last_scan = now
            # Each beam's pose: base tilted, column spinning during the 18.75 ms of the scan.
            beam_t = t_spin + np.arange(BEAMS) * time_increment
            ranges = np.empty(BEAMS, dtype=np.float32)
            r_base = rot(q_base)
            for i in range(0, BEAMS, 60):  # pose per block of 60 beams (< 0.06 deg of spin)
                q = quat_mul(q_base, quat_mul(quat_about((0, 0, 1), spin_rate * beam_t[i]), laser_mount))
                r = rot(q)
                a = angles[i:i + 60]
                d = r[:, 0:1] * np.cos(a) + r[:, 1:2] * np.sin(a)
                origin_z = (r_base @ np.array([0.0, 0.0, HEIGHT]))[2]
                with np.errstate(divide='ignore', invalid='ignore'):
                    hit = np.where(d[2] < -1e-6, -origin_z / d[2], np.inf)
                if puddle:
                    origin = r_base @ np.array([0.0, 0.0, HEIGHT])
                    px = origin[0] + hit * d[0]
                    py = origin[1] + hit * d[1]
                    with np.errstate(invalid='ignore'):
                        wet = np.hypot(px - puddle[0], py - puddle[1]) <= puddle[2]
                    hit = np.where(wet, np.inf, hit)
                ranges[i:i + 60] = np.where(hit <= 30.0, hit, np.inf)
            scan = LaserScan()
            scan.header.stamp = now
            scan.header.frame_id = 'laser_link'
            scan.angle_min, scan.angle_max = float(angles[0]), float(angles[-1])
            scan.angle_increment = 1.5 * math.pi / (BEAMS - 1)
            scan.time_increment = time_increment
            scan.scan_time = 0.025
            scan.range_min, scan.range_max = 0.1, 30.0
            if bad_scans and n_scan % 5 == 1:
                ground = np.nonzero(np.isfinite(ranges))[0]
                ranges[ground[::max(1, len(ground) // 20)][:20]] = np.nan
            scan.ranges = ranges.tolist()
            if bad_scans and n_scan % 7 == 3:
                scan.ranges = scan.ranges[:-10]
            if bad_scans and n_scan % 13 == 5:
                scan.time_increment = float('nan')
            scan_pub.publish(scan)
            n_scan += 1
            if labels:
                lab = np.where(np.isfinite(ranges), PointLabel.TRAVERSABLE, PointLabel.NONE).astype(np.uint8)
                label_pub.publish(ScanLabels(header=scan.header, labels=lab.tobytes(),
                                             object_classes=bytes(BEAMS)))
        if rate:
            rate.sleep()


if __name__ == '__main__':
    main()
