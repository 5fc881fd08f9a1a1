<!-- Navigation: odometry, polar maps, direction choice, steering, waypoint navigator (headless).
     A thin include of andabata_navigation's own launch file; the GPS datum of local (east/north)
     waypoints is read from the world file, its one source. -->
<launch>
  <arg name="use_sim_time" default="true"/>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <!-- loaded over navigation.yaml (andabata_navigation's navigation.launch); empty: none -->
  <arg name="nav_overlay" default=""/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <include file="$(find andabata_navigation)/launch/navigation.launch">
    <arg name="nav_overlay" value="$(arg nav_overlay)"/>
  </include>
  <param name="waypoint_navigator/datum_latitude" type="double"
         command="rosrun andabata_bringup world_datum latitude $(arg world)"/>
  <param name="waypoint_navigator/datum_longitude" type="double"
         command="rosrun andabata_bringup world_datum longitude $(arg world)"/>
</launch>
