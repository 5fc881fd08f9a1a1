# andabata_bullet_sim: every tunable number of the simulator, in SI units.
# Drive constants (y_icr, v_max, tread time constant) come from andabata_description/config/robot.yaml,
# geometry and masses from andabata_description/urdf/andabata.urdf.
physics:
  rate: 100                     # [Hz] fixed physics step; every sensor rate but the laser's must divide it
  solver_iterations: 30         # [-] constraint solver iterations per step
  gravity: 9.81                 # [m/s^2]
  terrain_tile: 5.0             # [m] side of the height-field tiles (cheaper rays)
  terrain_skirt: 15.0           # [m] the terrain goes on this far beyond the world's extent at its edge heights (laser range)
  friction: 1.0                 # [-] Coulomb coefficient of wheels and of terrain (pybullet multiplies them)
  slip_regularisation: 0.25     # [m/s] slip speed below which wheel friction is viscous (>= 0.22 at 100 Hz, for stability)
  stiction_time: 0.2            # [s] slip integrated this long adds its own friction: a slow slip stops (no creep down a slope)
  stiction_cap: 3.0             # [-] ... up to this many slip_regularisation of slip: static friction ~0.95 friction
  wheel_max_torque: 30.0        # [N m] per wheel motor
  suspension_stiffness: 3976.6  # [N/m] per prismatic suspension joint (paper)
  suspension_damping: 75.76     # [kg/s] per prismatic suspension joint (paper)
  settle_time: 1.0              # [s] physics run before t = 0 so that the robot rests on its wheels
  cmd_conflict_window: 0.5      # [s] cmd_vel from two nodes this close in sim time: the motor driver stops until one alone has commanded this long (drive.CommandArbiter)
  cmd_timeout: 0.2              # [s] of sim time without cmd_vel before the motor driver stops (the steering's own imu_timeout / scan_timeout: a dead steering stops the robot within 0.5 s with braking)
laser:
  rate: 40                      # [Hz] 2D scans (Hokuyo UTM-30LX-EW)
  beams: 1081                   # [-] 270 deg at 0.25 deg
  angle_min: -2.356194490       # [rad] -135 deg; 0 is straight up
  angle_max: 2.356194490        # [rad] +135 deg
  range_min: 0.1                # [m]
  range_max: 15.0               # [m]
  range_noise_std: 0.015        # [m] Gaussian; +-3 cm at two sigma
  dropout_incidence_full: 1.309 # [rad] 75 deg: returns fade beyond this angle of incidence...
  dropout_incidence_none: 1.536 # [rad] 88 deg: ...to none here (dark ground at grazing incidence)
  time_increment: 1.7361111e-05 # [s] between beams: 25 ms / 1440 steps per revolution
  half_turn_period: 3.3         # [s] half a turn of the spinning head = one full 3D scan
process:
  steps_ahead: 8                # [-] physics steps the core (own process) runs ahead of publishing; cmd_vel applies that much later
clock:
  rate: 50                      # [Hz] /clock messages (each wakes every node's timers: ~100 us per rospy node)
joint_states:
  rate: 100                     # [Hz]
imu:
  rate: 50                      # [Hz]
  roll_pitch_noise_std: 0.0087  # [rad] inclinometers, 0.5 deg
  yaw_noise_std: 0.0175         # [rad] compass, 1 deg
  gyro_noise_std: 0.005         # [rad/s]
  accel_noise_std: 0.05         # [m/s^2]
magnetometer:                   # imu/mag (sensor_msgs/MagneticField, REP 145: tesla in imu_link), read with the IMU
  field_horizontal: 2.8e-5      # [T] horizontal intensity of the Earth's field (mid-latitudes: 20-30 uT)
  field_up: -3.5e-5             # [T] its vertical component, up positive (northern hemisphere: down)
  declination: 0.0              # [rad] magnetic north east of true north (+); imu/data's yaw is magnetic too (a phone's)
  noise_std: 5.0e-7             # [T] per axis; ~1 deg of heading with 28 uT horizontal
gps:
  rate: 1                       # [Hz] smartphone receiver
  noise_std: 0.5                # [m] horizontal, per axis, before quantisation
  resolution: 1.0               # [m] horizontal resolution (paper)
  altitude_noise_std: 1.0       # [m]
ground_truth:
  rate: 50                      # [Hz] ground_truth/odom
  collision_rate: 20            # [Hz] contact checks for ground_truth/collisions
  max_traversable_slope: 0.3491 # [rad] 20 deg: steeper terrain is labelled nontraversable
sync:                           # synchronous mode (~synchronous): the stack keeps the clock
  run_on: 0.1                   # [s] sim time run past each half turn before holding (the assembler needs the next 2D scan + its TF)
  timeout: 10.0                 # [s] wall time a hold waits for the stack (a map, a late node) before running on
  max_lag: 0.1                  # [s] sim time the clock may run past the newest odom stamp and the newest cmd_vel received (>= 2 IMU periods)
  startup_timeout: 120.0        # [s] wall time the clock waits for publishers of ~sync_wait_for before starting anyway
