# Closed-loop test (paper's failure: overhanging branches): flat ground, a tree 1.2 m beside the
# straight line whose canopy (a sphere 1.6 m in radius centred 3.1 m up: foliage 1.5-4.7 m)
# overhangs the line at 2.0-4.2 m. The robot (0.81 m tall) drives under it.
name: test_overhang
extent: [40, 30]
terrain: {type: flat}
start: {x: -12.0, y: 0.0, yaw: 0.0}
objects:
  - {class: tree, x: 0.0, y: 1.2, trunk_radius: 0.15, trunk_height: 3.5, canopy_radius: 1.6,
     canopy_height: 3.1, canopy_density: 3.0}
