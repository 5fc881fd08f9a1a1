# One waypoint 10 m east of the test worlds' start (-12, 0), short of their obstacle.
waypoints:
  - {east: -2.0, north: 0.0}
