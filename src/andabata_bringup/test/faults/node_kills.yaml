# Each respawned node of the stack killed once during a 25 m mission (sim seconds since the
# robot first drives, the first nonzero cmd_vel), 10 s apart so it drives again before the
# next. roslaunch brings each back after respawn_delay 2 s (wall). Expected:
# - steering_node: the simulator's motor driver stops on cmd_timeout 0.2 s (sim), so stopped
#   by +0.5 s (with cmd_timeout 0.5 s it was +0.8 s: 0.03 m/s at +0.4 s, 0 until +1.1 s);
# - odometry_node: in sync mode the simulator holds its clock (it waits for odom, up to 10 s
#   wall) until the new odometry publishes: no sim time passes without it (else the steering's
#   near field has no TF for its scans: stale_scan after 0.2 s);
# - reactive_navigator, traversability_classifier, perception_manager (its two nodelet loaders
#   exit with it and are respawned too): no new map; the last stays valid for map_timeout 6.6 s
#   and the simulator holds its clock at the next half turn until a map comes (or 10 s wall);
# then driving again, the mission reached, no contact, each node in metrics.json's respawns.
start_on: cmd_vel
faults:
- {action: kill, node: /steering_node, start: 3.0}
- {action: kill, node: /odometry_node, start: 13.0}
- {action: kill, node: /reactive_navigator, start: 23.0}
- {action: kill, node: /traversability_classifier, start: 33.0}
- {action: kill, node: /perception_manager, start: 43.0}
