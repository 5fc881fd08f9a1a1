# Tunable numbers of andabata_navigation (paper sections 4-5; SPEC.md), one section per node:
# navigation.launch loads this file so that each section becomes that node's private parameters.
# Drive constants (y_icr, v_max, wheel_radius) are NOT here: andabata_description/config/robot.yaml.
# Parameters marked (live) can be changed with dynamic_reconfigure (cfg/*.cfg).

odometry_node:
  left_wheel_joints: [front_left_wheel, rear_left_wheel]      # encoder joints (URDF), left tread
  right_wheel_joints: [front_right_wheel, rear_right_wheel]   # encoder joints (URDF), right tread
  odom_frame: odom
  base_frame: base_link
  imu_frame: imu_link           # frame_id imu/data and imu/mag must carry (URDF link, aligned with base_link)
  yaw_source: imu               # heading from imu/data's orientation (imu) or imu/mag tilt-compensated (mag)
  magnetic_declination: 0.0     # [rad] magnetic north east of true north (+), applied to either heading
  mag_timeout: 0.1              # [s] (mag) newest imu/mag further than this from imu/data -> no update
  encoder_timeout: 0.5          # [s] joint_states older than this -> the treads count as stopped
  max_step: 0.5                 # [s] an IMU gap longer than this is not integrated
  max_ahead: 1.0                # [s] imu/data, joint_states stamped further ahead of the clock are dropped (a message from before the clock jumped back)
  # Attitude filter (gyro rates + inclinometers / compass): time constants of the pull towards
  # the readings; ~ reading noise / gyro noise (0.5 deg, 1 deg vs 0.005 rad/s); 0 = readings only.
  attitude_tau_roll_pitch: 1.7  # [s]
  attitude_tau_yaw: 3.5         # [s]
  attitude_gate: 0.17           # [rad] a reading this far from the gyro's prediction (10 sigma of the compass) is ignored ...
  attitude_gate_hold: 10.0      # [s] ... until such readings have lasted this long (then taken as they are: a compass re-initialised); the gyro drifts well under the gate in this time
  diagnostics:                  # on /diagnostics: odom rate outside [min, max] -> WARN
    rate: [25.0, 100.0]         # [Hz] one odom per imu/data message (50 Hz)
    window: 10                  # [-] the rate is measured over this many updates (~1 s each)

reactive_navigator:
  num_sectors: 32               # [-] world-aligned sectors of 11.25 deg, edges on E/N/W/S
  tau: 1.0682                   # [-] expansion ratio of the radii, eq. (7)
  num_radii: 10                 # [-] radii r_1..r_10 of eq. (7): 9 annuli
  max_radius: 10.0              # [m] r_10
  nontraversable_fraction: 0.15 # [-] at least this fraction of nontraversable points -> red
  traversable_fraction: 0.85    # [-] more than this fraction of traversable points -> green
  k1: 0.15                      # [-] (live) weight of the heading difference, eq. (9)
  k2: 0.15                      # [-] (live) weight of the previous-direction difference, eq. (9)
  k3: 1.0                       # [-] (live) weight of the sector's own clear cells, eq. (10)
  k4: 0.3                       # [-] (live) weight of the neighbours' clear cells, eq. (10)
  max_ahead: 1.0                # [s] odom, navigation_goal, points/classified stamped further ahead of the clock are dropped
  # Departures from the paper (README.md, "Departures from the paper"):
  footprint: robot_description  # costmap-style polygon [[x, y], ...] [m] in base_link, or
                                #     robot_description: the bounding rectangle of the URDF's
                                #     collision geometry (param /robot_description)
  footprint_padding: 0.05       # [m] (live) added to the footprint's half width for the corridor
  clearance_reach: 2.5          # [m] (live) obstacle points closer than this block the lines whose
                                #     swept corridor (footprint half width + padding) they touch
  close_turn: 0.35              # [rad] with an obstacle point within the footprint's turning circle
                                #     (circumradius + padding) only lines this close to the heading
  swept_arc:                    # the arc steering drives until the next map (README, "Swept arc")
    enabled: false              # [-] false: the straight corridor alone (README, "With the swept
                                #     arc and the near field": off, tall grass failed once with it)
    horizon: 1.5                # [s] sim time the arc is followed (longest gap between two maps:
                                #     t_s - 2 t_d = 1.4 s)
    step: 0.1                   # [s] the footprint (+ footprint_padding) is checked every step
    resolution: 0.01            # [rad] arcs are tabulated for heading errors this far apart
    steering: steering_node     # node whose v_sp, g and slow_turns give the arc
  lines_per_sector: 16          # [-] candidate lines per sector (1 = the paper's centre lines)
  step_height: 0.2              # [m] (live) a nontraversable point this high above its cell's ground
                                #     is an obstacle point (misclassified flat ground is not)
  overhang_height: 1.5          # [m] (live) ... and no higher than this (a canopy the robot
                                #     drives under is not; the robot is 0.81 m tall)
  sensor_frame: laser_link      # [-] URDF link of the scanner's optical centre: an obstacle point
                                #     below its ground moves to where its ray crossed the ground,
                                #     over the hole (README, "Ditch rims"); '' = where it lies
  negative_annuli: 4            # [-] (live) empty cell right after a green one, with points beyond,
                                #     within this many innermost annuli (r < 4.18 m) -> drop-off,
                                #     stops n(i) like red; 0 = paper (empty never stops)
  negative_blocked_annuli: 3    # [-] (live) a drop-off within this many annuli (r < 3.23 m) adds
                                #     the near edge of the green cell before it to the obstacles
  drop_height: 0.35             # [m] (live) a cell whose mean point height is this much below the
                                #     cell before it (1.5x: two before) is a drop-off too
  fill_from_previous_scan: true # [-] cells with no point of the current scan take the previous
                                #     scan's points (angular gaps of a scan while turning)
  obstacle_memory:              # obstacle points of earlier scans near the robot (README,
                                #     "Obstacle memory"): the blind wedge below the scanner
    max_age: 0.0                # [s] sim time; scans older than this are forgotten; 0 = off (off:
                                #     README, "With the swept arc"; 10 s as measured before)
    radius: 1.2                 # [m] remembered points this close to the robot still block
    resolution: 0.05            # [m] one remembered point per square this wide per scan
  route:                        # global hint: a path round the obstacles seen so far (README,
                                #     "Route"); its carrot's bearing replaces the goal's in G
    enabled: true               # [-] false: G uses the straight goal bearing (the paper)
                                #     (on: README, "Route": the rostests pass with it)
    max_age: 120.0              # [s] sim time obstacle points are remembered (~36 scans)
    range: 6.0                  # [m] obstacle points of a map this close to the robot are kept
                                #     (the polar map's obstacle points, computed this far)
    resolution: 0.1             # [m] grid cells; one remembered point per cell and scan
    window: 7.5                 # [m] half side of the grid around the robot (goal beyond: the
                                #     cell with the least path + straight distance to it)
    lookahead: 2.0              # [m] along the path to the carrot (~ the clearance reach)
    near_cost: 2.0              # [-] a step within the footprint's circumradius + padding of an
                                #     obstacle costs 1 + this per metre (inflation, costmap-style)
    carrot_band: 0.6            # [rad] when the chord to the carrot crosses a blocked cell, the
                                #     carrot is the farthest path point in view, and the lines
                                #     this close to its bearing need be clear only as far as it
                                #     (README, "Round a bend": one leg at a time)
  recovery:                     # instead of standing still (README, "Recovery"); sim time
    blocked_time: 1.0           # [s] no admissible line this long -> next recovery step
    stuck_window: 20.0          # [s] moved less than stuck_distance within this -> stuck
    stuck_distance: 0.5         # [m]
    oscillation_window: 20.0    # [s] this many side swaps of the direction vs the goal within
    oscillation_flips: 6        # [-]     the window -> oscillating
    oscillation_angle: 0.35     # [rad] ... counting only directions this far off the goal
    rounds: 2                   # [-] passes through the steps below before unreachable
    loop_radius: 1.0            # [m] back within this of where it was loop_time before -> loop
    loop_time: 40.0             # [s]
    progress_distance: 1.5      # [m] goal distance this far below its best -> progress, chain reset
    rescan_angle: 1.5708        # [rad] rescan turns in place by this much (toward the goal side)
    back_up_distance: 1.5       # [m] back_up reverses this far along the way it came
    wide_goal_weight: 0.3       # [-] wide_goal: weight of |goal - d| in G (paper: 1)
    budgets:                    # [s] sim time of each step, in this order
      rescan: 8.0
      back_up: 10.0
      other_side: 30.0
      wide_goal: 40.0
  t_d: 0.95                     # [s] (live) delay between the three maps of one scan, eq. (12)
  maps_per_scan: 3              # [-]
  goal_timeout: 2.0             # [s] navigation_goal older than this -> no goal direction
  odom_timeout: 0.5             # [s] odom older than this when a map is due -> map skipped
  frame_id: odom                # frame of the classified clouds and of the maps
  diagnostics:                  # traversability_map rate outside [min, max] -> WARN
    rate: [0.45, 1.8]           # [Hz] three maps per 3D scan of 3.3 s (0.9 Hz)
    window: 10                  # [-] updates (~1 s each)

steering_node:
  v_sp: 0.3                     # [m/s] (live) linear setpoint when the mission gives none
  g: 1.0                        # [1/s] (live) proportional heading gain, eq. (11)
  map_timeout: 6.6              # [s] (live) newest map older than this -> stop (2 t_s, t_s = 3.3 s)
  imu_timeout: 0.2              # [s] (live) imu/data silent this long -> stop
  goal_timeout: 2.0             # [s] (live) navigation_goal older than this -> stop
  slow_turns: true              # [-] (live) v = v_sp max(0, cos(heading error)): turn before driving
                                #     (not in the paper, eq. 11 keeps v = v_sp)
  watchdog_rate: 10.0           # [Hz] checks for a silent IMU (commands follow imu/data)
  max_ahead: 1.0                # [s] motion_direction, navigation_goal stamped further ahead of the clock are dropped
  near_field:                   # safety layer at the 40 Hz scan rate (README, "Near field"; ours)
    enabled: true               # [-] false: the speed follows the maps alone (the paper)
    footprint: robot_description  # polygon [[x, y], ...] [m] in base_link, or robot_description
                                #     (the URDF's collision geometry, as reactive_navigator's)
    padding: 0.05               # [m] added to the footprint's half width for the corridor
    min_height: 0.2             # [m] obstacle points stand this high above base_link's ground
    max_height: 1.5             # [m]     plane and no higher (the polar map's obstacle points)
    stop_distance: 0.5          # [m] an obstacle point this close ahead of the footprint's front
                                #     (behind its rear, reversing) in the corridor -> v = 0 that way
    slow_distance: 1.5          # [m] ... closer than this -> v scaled linearly down to 0
    memory: 3.4                 # [s] points of each 2D scan are kept this long (half turn 3.3 s)
    sweep_memory: 10.0          # [s] > 0: ... or, with the plane's azimuth from TF, until the plane
                                #     has swept pi in odom since (turning against the head's spin
                                #     takes longer), up to this long; 0 = memory alone
    moving_margin: 4.5          # [m] the corridor is this much wider each side for moving points:
                                #     a walker of up to 1.36 m/s is seen once before reaching it
    match_radius: 0.5           # [m] a point with no point in its own or a neighbouring square of
                                #     half this side (0.25-0.71 m) in the scans at least
    revisit: 1.0                # [s]     this old (a walker at 1.3 m/s has moved 1.3 m)...
    reference_memory: 10.0      # [s]     ...and at most this old is moving (the plane's previous
                                #     pass over it: a half turn, longer while turning against the
                                #     head's spin)
    scan_timeout: 0.2           # [s] no usable scan this long (8 scans) -> stop
    fixed_frame: odom           # the points are remembered in this frame
    base_frame: base_link
  diagnostics:                  # cmd_vel rate outside [min, max] -> WARN
    rate: [25.0, 100.0]         # [Hz] one command per imu/data message (50 Hz)
    window: 10                  # [-] updates (~1 s each)

waypoint_navigator:
  proximity_radius: 3.0         # [m] switch to the next waypoint within this distance
  # datum_latitude, datum_longitude [deg]: origin of local waypoints, set by navigation.launch
  # from its args (bringup's sim launches: the world file's datum); without them the first good
  # GPS fix is the datum.
  odom_frame: odom              # move_base_simple/goal poses are brought to this frame by TF...
  base_frame: base_link         # ...and taken relative to this one (the offset put at the GPS fix)
  tf_timeout: 0.5               # [s] wait this long for a goal's transform before refusing it
  gps_timeout: 10.0             # [s] no valid fix this long during a mission -> abort (no_gps)
  fix_timeout: 2.0              # [s] a fix older than this gives no goal direction
  mission_timeout: 1800.0       # [s] a longer mission is aborted (timeout); 0 = none
  no_progress_timeout: 300.0    # [s] distance to the waypoint not 1 no_progress_distance below its
                                #     best for this long -> abort (stuck); 0 = off (not in the paper);
                                #     a backstop: the recovery chain ends first (unreachable: ...)
  no_progress_distance: 1.0     # [m]
  rate: 5.0                     # [Hz] feedback and navigation_goal rate
  diagnostics:                  # navigation_goal rate off ~rate by more than tolerance -> WARN
    tolerance: 0.5              # [-] fraction of ~rate
    window: 10                  # [-] updates (~1 s each)

view_node:                      # headless views (sensor_msgs/Image), drawn only with subscribers
  image_size: 600               # [px] both views are image_size x image_size
  range: 12.0                   # [m] classified_top shows this far each way from the robot
                                #     (perception classifies points within 12 m)
  point_size: 2                 # [px] square per point in classified_top
  footprint: robot_description  # polygon [[x, y], ...] [m] in base_link, or robot_description
