# Closed-loop test (the paper's failure: a person walking faster than one 3.3 s scan can follow):
# flat ground, a walker (capsule 0.25 m in radius, 1.75 m tall) at 1.3 m/s crossing the straight
# line 6 m ahead of the start, back and forth between y = -12 and 12 m (a crossing every 18.5 s);
# start_delay times its first crossing to meet the robot there (found from a run without the
# near-field layer: steering_node/near_field/enabled false).
name: test_walker
extent: [40, 30]
terrain: {type: flat}
start: {x: -12.0, y: 0.0, yaw: 0.0}
objects:
  - {class: walker, points: [[-6.0, -12.0], [-6.0, 12.0]], speed: 1.3, radius: 0.25,
     height: 1.75, mode: back_and_forth, start_delay: 17.3}
