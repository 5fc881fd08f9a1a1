# Closed-loop test: the goal lies inside a closed fence, so it cannot be reached.
name: test_fence
extent: [40, 30]
terrain: {type: flat}
start: {x: -10.0, y: 0.0, yaw: 0.0}
objects:
  - {class: fence, points: [[6, -5], [16, -5], [16, 5], [6, 5], [6, -5]], height: 1.2}
