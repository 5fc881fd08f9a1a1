# One waypoint inside the closed fence of fence.yaml.
waypoints:
  - {east: 11.0, north: 0.0}
