# A second publisher on cmd_vel for 3 s from 2 s after the robot first drives: full speed ahead
# at 50 Hz (a teleop or a second stack left running), on a 10 m mission. Expected: the motor
# driver (bullet_sim, drive.CommandArbiter) sees commands from two nodes within
# cmd_conflict_window (0.5 s, sim.yaml) and stops the robot, naming both, until the steering
# alone has commanded for that long; then the mission goes on and is reached, no contact.
start_on: cmd_vel
faults:
- {action: flood, topic: cmd_vel, start: 2.0, duration: 3.0, rate: 50.0, field: linear.x, value: 1.0}
