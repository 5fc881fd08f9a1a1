<!-- Navigation: odometry, polar maps, direction choice, steering, waypoint navigator (headless).
     A thin include of andabata_navigation's own launch file. The world file gives the GPS datum
     of local (east/north) waypoints. -->
<launch>
  <arg name="use_sim_time" default="true"/>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <include file="$(find andabata_navigation)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
  </include>
</launch>
