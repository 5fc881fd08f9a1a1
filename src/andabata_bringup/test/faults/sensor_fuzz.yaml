# Malformed values on the real sensor messages during a 10 m mission (sim seconds since the
# robot first drives, the first nonzero cmd_vel), 1 s each, 3 s apart. Expected: no node
# dies, each dropped with a throttled error naming it, the mission reached, no contact:
# - imu/data orientation not a unit quaternion: odometry and steering drop it; the steering
#   sends zero at once (stopped from +0.7 s: braking and the 50 Hz loop, with margin);
# - gps/fix latitude NaN (named by the waypoint navigator), joint_states velocities infinite
#   (the odometry), imu/data orientation NaN (odometry and steering);
# - scan ranges negative: the scan assembler and the steering's near field drop each such scan
#   naming the negative ranges (before: below range_min they read as "too close", no points, a
#   clear view); the steering stops at its next command (stopped from +0.7 s, with margin);
# - imu/mag NaN: outcome only (unused with yaw_source imu).
start_on: cmd_vel
faults:
- {action: corrupt, topic: imu/data, start: 2.0, duration: 1.0, field: orientation.w, value: 2.0}
- {action: corrupt, topic: scan, start: 5.0, duration: 1.0, field: ranges, value: -1.0}
- {action: corrupt, topic: gps/fix, start: 8.0, duration: 1.0, field: latitude, value: nan}
- {action: corrupt, topic: joint_states, start: 11.0, duration: 1.0, field: velocity, value: inf}
- {action: corrupt, topic: imu/mag, start: 14.0, duration: 1.0, field: magnetic_field.x, value: nan}
- {action: corrupt, topic: imu/data, start: 17.0, duration: 1.0, field: orientation.z, value: nan}
