# One waypoint 25 m east of the test worlds' start (-12, 0), behind their obstacle.
waypoints:
  - {east: 13.0, north: 0.0}
