# Closed-loop test (paper's failure: overhanging branches): a low bough 0.4-0.5 m above the
# ground across the straight line, from a trunk at y = 1.4 m to y = -1.3 m. The robot (0.81 m
# tall) cannot pass under it and goes round its free end.
name: test_bough
extent: [40, 30]
terrain: {type: flat}
start: {x: -12.0, y: 0.0, yaw: 0.0}
objects:
  - {class: tree, x: 0.0, y: 1.4, trunk_radius: 0.15, trunk_height: 3.5, canopy_radius: 1.5,
     canopy_height: 4.0}
  - {class: box, name: bough, x: 0.0, y: 0.05, size: [0.12, 2.7, 0.1], z: 0.4}
