# Closed-loop test (paper's failure: a goal behind weeds): a stand of tall grass 4 m across
# (1 m high, solid for the robot) on the straight line, the goal 2 m behind it.
name: test_tall_grass
extent: [40, 30]
terrain: {type: flat}
start: {x: -12.0, y: 0.0, yaw: 0.0}
objects:
  - {class: grass, x: 0.0, y: 0.0, radius: 2.0, height: 1.0, density: 4.0}
