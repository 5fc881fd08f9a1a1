# Silent drivers during a 10 m mission (times: sim seconds since the stack's clock started; the
# robot starts to drive after its first map, at ~7.3 s). Expected: stopped within 0.6 s while the
# lidar is silent (steering's near field: no 2D scan for scan_timeout 0.2 s) and while the IMU
# is (steering's imu_timeout 0.2 s), and while joint_states are (the odometry then publishes
# encoder_timeout = 0.5 s late, so the near field finds no TF for the scans); driving again when
# they are back; the mission is reached, no contact.
- {action: drop, topic: scan, start: 9.0, duration: 2.0}
- {action: drop, topic: imu/data, start: 13.0, duration: 1.0}
- {action: drop, topic: joint_states, start: 16.0, duration: 1.0}
