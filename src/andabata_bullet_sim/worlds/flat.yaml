# An empty flat world: lidar geometry, drive tests.
name: flat
extent: [50, 50]
terrain: {type: flat}
start: {x: 0, y: 0, yaw: 0}
