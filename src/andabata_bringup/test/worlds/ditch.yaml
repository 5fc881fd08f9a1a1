# Closed-loop test: flat ground, a deep ditch across the straight line to the goal.
name: test_ditch
extent: [40, 30]
terrain: {type: flat}
start: {x: -12.0, y: 0.0, yaw: 0.0}
objects:
  - {class: ditch, x: 0.0, y: 0.5, length: 2.0, width: 6.0, depth: 0.8}
