# An impossible fix (latitude 91 deg, status FIX) for 3 s, then the fix jumps 20 m north
# (1.8e-4 deg of latitude) for 3 s, during a 10 m mission (times: sim seconds since the robot
# first drives). Expected: neither finishes the mission early (the navigator refuses the
# impossible fix; the jump moves the goal direction for 3 s only); the mission is reached at
# the real waypoint, no contact.
start_on: cmd_vel
faults:
- {action: corrupt, topic: gps/fix, start: 1.0, duration: 3.0, field: latitude, value: 91.0}
- {action: offset, topic: gps/fix, start: 5.0, duration: 3.0, field: latitude, value: 1.8e-4}
