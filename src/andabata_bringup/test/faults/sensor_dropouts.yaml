# Silent drivers during a 10 m mission (times: sim seconds since the stack's clock started; the
# robot starts to drive after its first map, ~4-5 s). Expected: the robot is held while the IMU
# is silent (steering's imu_timeout 0.2 s) and while joint_states are (odometry's
# encoder_timeout 0.5 s, then no odom: no map, and the newest map ages); it drives through the
# lidar's silence on the map of the last scan (map_timeout 6.6 s); the mission is reached, no
# contact.
- {action: drop, topic: scan, start: 7.0, duration: 2.0}
- {action: drop, topic: imu/data, start: 11.0, duration: 1.0}
- {action: drop, topic: joint_states, start: 14.0, duration: 1.0}
