# One waypoint 16 m east of the test worlds' start (-12, 0), 2 m behind tall_grass.yaml's stand.
waypoints:
  - {east: 4.0, north: 0.0}
