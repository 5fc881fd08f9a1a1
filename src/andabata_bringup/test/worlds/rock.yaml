# Closed-loop test: flat ground, one big rock on the straight line to the goal.
name: test_rock
extent: [40, 30]
terrain: {type: flat}
start: {x: -12.0, y: 0.0, yaw: 0.0}
objects:
  - {class: rock, x: 0.0, y: 0.3, size: [1.6, 1.6, 1.0]}
