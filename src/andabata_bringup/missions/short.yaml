# Short mission for tests (default world): ~24 m east, past the landmark rock at (0, -12).
# Waypoints in local metres east/north of the world datum.
proximity_radius: 3.0   # [m]
speed: 0.3              # [m/s]
start: {x: -12.0, y: -12.0, yaw: 0.0}
waypoints:
  - {east: 12.0, north: -12.0}
