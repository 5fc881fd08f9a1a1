# Short mission of the drift measurement: one waypoint 25 m from the start (east, north [m] of
# the world's datum), the paper's proximity radius and speed.
waypoints:
  - {east: 20.0, north: 15.0}
proximity_radius: 3.0
speed: 0.3
