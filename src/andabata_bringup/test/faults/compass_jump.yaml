# The compass 90 deg off for 5 s from 2 s after the robot first drives, on a 10 m mission (a
# heading sensor near steel, or one that flips). Expected: the readings are far outside
# attitude_gate (0.17 rad) of the gyro's prediction and last less than attitude_gate_hold (10 s,
# navigation.yaml), so the odometry ignores them, the gyro carrying the yaw: odom's yaw stays
# within a few degrees of the true one, and so does imu/heading, which the steering follows:
# the robot does not turn away; the mission is reached at the real waypoint, no contact.
start_on: cmd_vel
faults:
- {action: rotate, topic: imu/data, start: 2.0, duration: 5.0, field: orientation, value: 90.0}
