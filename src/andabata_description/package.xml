<?xml version="1.0"?>
<package format="3">
  <name>andabata_description</name>
  <version>0.1.0</version>
  <description>The Andabata robot itself: its URDF (geometry, joints, masses, sensor frames) and
    its drive constants (config/robot.yaml). No code; at the bottom of the package graph.</description>
  <maintainer email="andabata@example.org">Andabata developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
</package>
