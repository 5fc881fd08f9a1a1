# run_mission: when a mission is over, and what it listens to. Command-line options override.
limits:
  time_limit_factor: 3.0      # [-] time limit = factor x straight route / speed + margin
  time_limit_margin: 60.0     # [s] sim time added to the limit (start-up, turning on the spot)
  stuck_time: 60.0            # [s] sim-time window over which the robot must make progress ...
  stuck_distance: 0.5         # [m] ... at least this far, horizontally
  stop_on_collision: true     # end the mission on the first contact with anything but the ground
  stop_on_ditch: true         # end the mission when the robot's centre is over a ditch
startup:
  master_timeout: 20.0        # [s] wall time for the private master to answer
  goal_timeout: 180.0         # [s] wall time for the mission client's goal to be accepted
  clock_stall_timeout: 60.0   # [s] wall time without /clock advancing -> the simulator is stuck
  respawn_wait: 15.0          # [s] wall time a dead node has to come back (respawn) before the run fails
  playback_drain: 8.0         # [s] wall time after the bag ends for the last scan to come through
shutdown:
  roslaunch_sigint_timeout: 25.0  # [s] wall time roslaunch gets to stop its nodes after SIGINT
  process_kill_timeout: 5.0       # [s] wall time after SIGTERM before SIGKILL
log:
  cloud_stride: 5             # [-] keep every n-th classified cloud in mission_log.npz (figures)
  truth_rate: 20.0            # [Hz] ground-truth samples kept for the report
action: follow_waypoints      # FollowWaypoints action namespace of the waypoint navigator
