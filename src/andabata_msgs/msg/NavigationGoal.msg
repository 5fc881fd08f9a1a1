# Mission state from waypoint_navigator to reactive_navigator and steering, on topic
# `navigation_goal`, published at the navigator's rate (5 Hz) whether or not a mission runs.
# The robot moves only while active and valid and the message is recent.
std_msgs/Header header   # stamp: when it was computed; frame_id: odom (direction's frame)
bool active              # a mission is running
bool valid               # the goal direction is known (a recent GPS fix); false: no motion
uint32 waypoint_index    # current waypoint (0-based)
float64 direction        # [rad] to the current waypoint, ccw from east; NaN when not valid
float64 distance         # [m] from the GPS position to the current waypoint; NaN when not valid
float64 speed            # [m/s] linear setpoint v_sp of the mission; 0 = the steering default
