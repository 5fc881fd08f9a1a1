<!-- Andabata navigation: odometry, reactive navigator (polar map + direction), steering and the
     waypoint mission server. Bringup's launch files include this one. -->
<launch>
  <!-- Origin of local (east/north) waypoints [deg]; empty: the first good GPS fix. -->
  <arg name="datum_latitude" default=""/>
  <arg name="datum_longitude" default=""/>
  <!-- Drive constants (robot/*) and robot_description: loaded here unless the including launch already does. -->
  <arg name="load_robot_params" default="true"/>
  <arg name="config" default="$(find andabata_navigation)/config/navigation.yaml"/>
  <!-- A YAML of the config's layout loaded over it (e.g. andabata_tune's best_overlay.yaml);
       empty: none. -->
  <arg name="nav_overlay" default=""/>
  <!-- The steering's heading: the odometry's imu/heading (its filtered attitude: declination,
       imu/mag, a flipped compass ignored), so that it agrees with odom's; imu/data bypasses it. -->
  <arg name="steering_imu" default="imu/heading"/>
  <!-- false: something else publishes navigation_goal (tests, a teleoperation tool). -->
  <arg name="waypoint_navigator" default="true"/>
  <!-- views/polar_map, views/classified_top: drawn only while someone subscribes -->
  <arg name="views" default="true"/>

  <rosparam if="$(arg load_robot_params)" command="load"
            file="$(find andabata_description)/config/robot.yaml"/>
  <!-- The URDF: reactive_navigator's footprint (footprint: robot_description) -->
  <param if="$(arg load_robot_params)" name="robot_description"
         textfile="$(find andabata_description)/urdf/andabata.urdf"/>
  <!-- One section per node name: each becomes that node's private parameters. -->
  <rosparam command="load" file="$(arg config)"/>
  <rosparam if="$(eval nav_overlay != '')" command="load" file="$(arg nav_overlay)"/>

  <!-- respawn (issue 15): a node that dies comes back after 2 s (wall); meanwhile the robot stops
       (steering: no map / IMU / scans with odom TF; the simulator: cmd_vel timeout). Not the
       waypoint navigator: it holds the mission's goal, which a new one would not have; its
       death ends the run (run_mission names it) and the steering stops on goal_timeout. -->
  <node pkg="andabata_navigation" type="odometry_node.py" name="odometry_node" output="screen"
        respawn="true" respawn_delay="2"/>
  <node pkg="andabata_navigation" type="reactive_navigator_node.py" name="reactive_navigator"
        output="screen" respawn="true" respawn_delay="2"/>
  <node pkg="andabata_navigation" type="steering_node.py" name="steering_node" output="screen"
        respawn="true" respawn_delay="2">
    <remap from="imu/data" to="$(arg steering_imu)"/>
  </node>
  <node if="$(arg views)" pkg="andabata_navigation" type="view_node.py" name="view_node"
        output="screen"/>
  <node if="$(arg waypoint_navigator)" pkg="andabata_navigation" type="waypoint_navigator_node.py"
        name="waypoint_navigator" output="screen">
    <param if="$(eval arg('datum_latitude') != '')" name="datum_latitude" type="double"
           value="$(arg datum_latitude)"/>
    <param if="$(eval arg('datum_longitude') != '')" name="datum_longitude" type="double"
           value="$(arg datum_longitude)"/>
  </node>
</launch>
