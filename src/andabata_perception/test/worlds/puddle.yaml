# rostest no_return_puddle.test: flat ground, one puddle 2-4 m in front of the robot. Not a
# training, validation or bench world.
name: test_puddle
extent: [30, 30]
terrain: {type: flat}
start: {x: 0.0, y: 0.0, yaw: 0.0}
objects:
  - {class: puddle, x: 3.0, y: 0.0, radius: 1.0}
