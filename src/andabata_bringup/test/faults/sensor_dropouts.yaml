# Silent drivers during a 10 m mission (times: sim seconds since the stack's clock started; the
# robot starts to drive after its first map, at ~7.3 s). Expected: the robot drives through the
# lidar's silence on the map of the last scan (map_timeout 6.6 s; the half turn with the gap is
# refused by the assembler); it is stopped within 0.6 s while the IMU is silent (steering's
# imu_timeout 0.2 s) and drives on when it is back; without joint_states the odometry counts the
# treads as stopped after encoder_timeout (0.5 s) and the robot drives on (known gap: the pose
# freezes for that time); the mission is reached, no contact.
- {action: drop, topic: scan, start: 7.0, duration: 2.0}
- {action: drop, topic: imu/data, start: 11.0, duration: 1.0}
- {action: drop, topic: joint_states, start: 14.0, duration: 1.0}
