# Direction chosen on one polar traversability map by minimising J = G / T (paper eqs. 8-10).
# All angles in the odom frame [rad], counter-clockwise from east, wrapped to [-pi, pi].
std_msgs/Header header       # frame_id: odom; stamp: same as the map it was chosen on
uint32 scan_id               # 3D scan of that map
uint8 map_index              # 0, 1 or 2
bool valid                   # false: no admissible sector (see andabata_navigation README); robot stops
int16 sector                 # index of the chosen sector, -1 when not valid
float64 direction            # chosen direction d_j [rad]
float64 goal_direction       # direction to the current waypoint [rad]
float64 heading              # robot heading when the map was built [rad]
float64 previous_direction   # previously selected direction [rad]
float64[] g                  # G(d_i) per sector (eq. 9) [rad]
float64[] t                  # T(i) per sector (eq. 10) [cells]
float64[] j                  # J = G / T per sector [rad / cell]; +inf for inadmissible sectors
uint8[] n                    # n(i): traversable cells counted from the inside out, per sector
