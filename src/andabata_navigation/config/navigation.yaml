# Tunable numbers of andabata_navigation (paper sections 4-5; SPEC.md). Drive constants
# (y_icr, v_max, wheel_radius) are NOT here: they live in andabata_bringup/config/robot.yaml.
# navigation.launch loads each section into the private namespace of its node.

odometry:
  left_wheel_joints: [front_left_wheel_joint, rear_left_wheel_joint]    # encoder joints of the left tread
  right_wheel_joints: [front_right_wheel_joint, rear_right_wheel_joint] # encoder joints of the right tread
  odom_frame: odom
  base_frame: base_link
  encoder_timeout: 0.5          # [s] older joint_states are treated as standstill

polar_map:
  num_sectors: 32               # [-] world-aligned sectors of 11.25 deg, edges on E/N/W/S
  tau: 1.0682                   # [-] expansion ratio of the radii, eq. (7)
  num_radii: 10                 # [-] radii r_1..r_10, eq. (7): 9 annuli
  max_radius: 10.0              # [m] r_10
  nontraversable_fraction: 0.15 # [-] at least this fraction of nontraversable points -> red
  traversable_fraction: 0.85    # [-] more than this fraction of traversable points -> green

direction:
  k1: 0.15                      # [-] weight of the heading difference, eq. (9)
  k2: 0.15                      # [-] weight of the previous-direction difference, eq. (9)
  k3: 1.0                       # [-] weight of the sector's own clear cells, eq. (10)
  k4: 0.3                       # [-] weight of the neighbouring sectors' clear cells, eq. (10)
  blocked_annuli: 1             # [-] a red cell in the innermost this-many annuli blocks the sector

schedule:
  t_d: 0.95                     # [s] delay between the three maps of one scan, eq. (12)
  maps_per_scan: 3              # [-]
  t_s: 3.3                      # [s] period of the 3D scans (used for the default timeouts)

steering:
  v_sp: 0.3                     # [m/s] linear setpoint when the mission gives none
  g: 1.0                        # [1/s] proportional heading gain, eq. (11)
  map_timeout: 6.6              # [s] newest map older than this -> stop (2 * t_s)
  imu_timeout: 0.2              # [s] imu/data silent this long -> stop
  goal_timeout: 2.0             # [s] navigation_goal older than this -> stop
  rate: 50.0                    # [Hz] watchdog check rate (commands follow imu/data)

waypoints:
  proximity_radius: 3.0         # [m] switch to the next waypoint within this distance
  datum_latitude: 0.0           # [deg] origin of local (east/north) waypoints; set from the world file
  datum_longitude: 0.0          # [deg]
  gps_timeout: 10.0             # [s] no valid fix this long during a mission -> abort (no_gps)
  mission_timeout: 1800.0       # [s] a mission lasting longer is aborted (timeout); 0 = none
  rate: 5.0                     # [Hz] feedback and navigation_goal rate
