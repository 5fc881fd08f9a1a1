<?xml version="1.0"?>
<!-- Andabata (Mandow et al.): 41 kg skid-steered field robot, 0.67 x 0.54 x 0.81 m.
     The one description of its geometry, read by the simulator and robot_state_publisher.
     Plain URDF (no xacro in Debian). Frames (REP 103): x forward, y left, z up.
     base_link: on the ground plane under the centre of the wheels, at rest on flat ground
     (suspension at q = 0), so its z = 0 is the ground and the optical centre is at z = 0.73 m.
     Wheel centres at x = +-0.225, y = +-0.23 m: with isotropic Coulomb friction a square
     skid-steer base turns about ICRs at y = (a^2 + b^2) / b = 0.45 m (robot.yaml y_icr).
     Suspension: prismatic joints along z, q > 0 = compression, stroke 6.5 cm centred on the
     rest position; spring and damping are joint forces applied by the simulator
     (andabata_bullet_sim/config/sim.yaml), not URDF dynamics.
     Wheels collide as spheres of the wheel radius: one contact point straight under the
     axle on any terrain, and half the physics cost of cylinders on a height field.
     laser_link: x axis up along the spin axis, scanning plane = its xy plane (vertical),
     LaserScan angle 0 straight up, the 90 deg blind wedge straight down. -->
<robot name="andabata">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="orange"><color rgba="1.0 0.5 0.1 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <mass value="24.09"/>
      <inertia ixx="0.325215" ixy="0" ixz="0" iyy="0.96621" iyz="0" izz="1.16134"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><box size="0.67 0.36 0.18"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><box size="0.67 0.36 0.18"/></geometry>
    </collision>
  </link>

  <!-- battery and on-board computer inside the chassis: mass only -->
  <link name="battery_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.01625" ixy="0" ixz="0" iyy="0.03625" iyz="0" izz="0.0425"/>
    </inertial>
  </link>

  <joint name="battery_joint" type="fixed">
    <parent link="base_link"/>
    <child link="battery_link"/>
    <origin xyz="0 0 0.17" rpy="0 0 0"/>
  </joint>

  <link name="computer_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.00708333" ixy="0" ixz="0" iyy="0.00708333" iyz="0" izz="0.0133333"/>
    </inertial>
  </link>

  <joint name="computer_joint" type="fixed">
    <parent link="base_link"/>
    <child link="computer_link"/>
    <origin xyz="0 0 0.26" rpy="0 0 0"/>
  </joint>

  <!-- column carrying the smartphone (GPS, inclinometers, gyros, compass) and the scanner -->
  <link name="column_link">
    <inertial>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0109562" ixy="0" ixz="0" iyy="0.0109562" iyz="0" izz="0.0003125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.36"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.36"/></geometry>
    </collision>
  </link>

  <joint name="column_joint" type="fixed">
    <parent link="base_link"/>
    <child link="column_link"/>
    <origin xyz="0 0 0.30" rpy="0 0 0"/>
  </joint>

  <link name="gps_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0001825" ixy="0" ixz="0" iyy="0.0006625" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.08 0.03"/></geometry>
      <material name="black"/>
    </visual>
  </link>

  <joint name="gps_joint" type="fixed">
    <parent link="column_link"/>
    <child link="gps_link"/>
    <origin xyz="0 0 0.28" rpy="0 0 0"/>
  </joint>

  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="gps_link"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- 2D scanner spun about the vertical axis through its optical centre (h = 0.73 m) -->
  <link name="laser_mount_link">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000283333" ixy="0" ixz="0" iyy="0.000283333" iyz="0" izz="0.000533333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.02"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.02"/></geometry>
    </collision>
  </link>

  <joint name="laser_rotation" type="continuous">
    <parent link="column_link"/>
    <child link="laser_mount_link"/>
    <origin xyz="0 0 0.43" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="10"/>
  </joint>

  <link name="laser_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.000651525" ixy="0" ixz="0" iyy="0.000651525" iyz="0" izz="0.00042"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.087"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.087"/></geometry>
    </collision>
  </link>

  <joint name="laser_joint" type="fixed">
    <parent link="laser_mount_link"/>
    <child link="laser_link"/>
    <origin xyz="0 0 0" rpy="0 -1.570796327 0"/>
  </joint>

  <link name="front_left_suspension_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000266667" ixy="0" ixz="0" iyy="0.000426667" iyz="0" izz="0.000266667"/>
    </inertial>
  </link>

  <joint name="front_left_suspension" type="prismatic">
    <parent link="base_link"/>
    <child link="front_left_suspension_link"/>
    <origin xyz="0.225 0.23 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0325" upper="0.0325" effort="1000" velocity="5"/>
  </joint>

  <link name="front_left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00364" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.00364"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.1" length="0.08"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>

  <joint name="front_left_wheel" type="continuous">
    <parent link="front_left_suspension_link"/>
    <child link="front_left_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>

  <link name="front_right_suspension_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000266667" ixy="0" ixz="0" iyy="0.000426667" iyz="0" izz="0.000266667"/>
    </inertial>
  </link>

  <joint name="front_right_suspension" type="prismatic">
    <parent link="base_link"/>
    <child link="front_right_suspension_link"/>
    <origin xyz="0.225 -0.23 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0325" upper="0.0325" effort="1000" velocity="5"/>
  </joint>

  <link name="front_right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00364" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.00364"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.1" length="0.08"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>

  <joint name="front_right_wheel" type="continuous">
    <parent link="front_right_suspension_link"/>
    <child link="front_right_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>

  <link name="rear_left_suspension_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000266667" ixy="0" ixz="0" iyy="0.000426667" iyz="0" izz="0.000266667"/>
    </inertial>
  </link>

  <joint name="rear_left_suspension" type="prismatic">
    <parent link="base_link"/>
    <child link="rear_left_suspension_link"/>
    <origin xyz="-0.225 0.23 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0325" upper="0.0325" effort="1000" velocity="5"/>
  </joint>

  <link name="rear_left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00364" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.00364"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.1" length="0.08"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>

  <joint name="rear_left_wheel" type="continuous">
    <parent link="rear_left_suspension_link"/>
    <child link="rear_left_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>

  <link name="rear_right_suspension_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000266667" ixy="0" ixz="0" iyy="0.000426667" iyz="0" izz="0.000266667"/>
    </inertial>
  </link>

  <joint name="rear_right_suspension" type="prismatic">
    <parent link="base_link"/>
    <child link="rear_right_suspension_link"/>
    <origin xyz="-0.225 -0.23 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0325" upper="0.0325" effort="1000" velocity="5"/>
  </joint>

  <link name="rear_right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00364" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.00364"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.1" length="0.08"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.570796327 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>

  <joint name="rear_right_wheel" type="continuous">
    <parent link="rear_right_suspension_link"/>
    <child link="rear_right_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>

</robot>
