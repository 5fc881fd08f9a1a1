# Direction chosen on one polar traversability map by minimising J = G / T (paper eqs. 8-10).
# All angles in the odom frame [rad], counter-clockwise from east, wrapped to [-pi, pi].
std_msgs/Header header       # frame_id: odom; stamp: same as the map it was chosen on
uint32 scan_id               # 3D scan of that map
uint8 map_index              # 0, 1 or 2
# mode: how steering follows `direction` (DRIVE: the paper; the others are recovery steps)
uint8 DRIVE=0                # drive toward direction
uint8 TURN=1                 # turn in place to face direction
uint8 REVERSE=2              # back up toward direction, the rear first
bool valid                   # false: no admissible sector and no recovery step; robot stops
int16 sector                 # index of the chosen sector, -1 when not valid
uint8 mode                   # DRIVE, TURN or REVERSE
float64 direction            # chosen direction d_j [rad]
float64 goal_direction       # direction to the current waypoint [rad]
float64 heading              # robot heading when the map was built [rad]
float64 previous_direction   # previously selected direction [rad]
float64[] g                  # G(d_i) per sector (eq. 9) [rad]
float64[] t                  # T(i) per sector (eq. 10) [cells]
float64[] j                  # J = G / T per sector [rad / cell]; +inf for inadmissible sectors
uint8[] n                    # n(i): traversable cells counted from the inside out, per sector
string recovery              # recovery step running ('' none), or 'unreachable: ...' when exhausted
