# Like the paper's simulated run: three distant waypoints across the default world,
# ~158 m of straight legs (more with detours). Local metres east/north of the world datum.
proximity_radius: 3.0   # [m]
speed: 0.3              # [m/s]
start: {x: -22.0, y: 5.0, yaw: 0.0}
waypoints:
  - {east: 22.0, north: -22.0}
  - {east: -22.0, north: 22.0}
  - {east: 22.0, north: 22.0}
