# Closed-loop test (paper's failure: puddles, no returns read as free ground): flat ground, a
# puddle 3 m across on the straight line, 12 m ahead of the start. Water swallows the laser
# beam; perception marks the expected ground without return NO_RETURN and navigation goes round.
name: test_puddle_mission
extent: [40, 30]
terrain: {type: flat}
start: {x: -12.0, y: 0.0, yaw: 0.0}
objects:
  - {class: puddle, x: 0.0, y: 0.0, radius: 1.5}
