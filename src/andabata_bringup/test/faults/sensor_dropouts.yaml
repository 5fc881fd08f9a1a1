# Silent drivers during a 10 m mission (times: sim seconds since the robot first drives, the
# first nonzero cmd_vel). Expected: stopped within 0.6 s while the lidar is silent (steering's
# near field: no 2D scan for scan_timeout 0.2 s) and while the IMU is (steering's imu_timeout
# 0.2 s), and while joint_states are (the odometry then publishes encoder_timeout = 0.5 s late,
# so the near field finds no TF for the scans); driving again when they are back; the mission
# is reached, no contact.
start_on: cmd_vel
faults:
- {action: drop, topic: scan, start: 2.0, duration: 2.0}
- {action: drop, topic: imu/data, start: 6.0, duration: 1.0}
- {action: drop, topic: joint_states, start: 9.0, duration: 1.0}
