# The GPS silent for 30 s from 2 s after the robot first drives, on a 10 m mission (the
# paper's field runs lose the fix under trees). Expected: no fix younger than fix_timeout (2 s,
# navigation.yaml) gives no goal direction, so the robot stops (by +2.7 s, with braking and
# margin); with no valid fix for gps_timeout (10 s) the waypoint navigator aborts the mission
# `no_gps` instead of waiting or guessing; no contact.
start_on: cmd_vel
faults:
- {action: drop, topic: gps/fix, start: 2.0, duration: 30.0}
