<!-- mission.launch with steering_node's near-field layer off: the "before" of the walker world
     (andabata_navigation README, "Near field"): give this file to run_mission as its launch file. -->
<launch>
  <arg name="world" default="$(find andabata_bringup)/test/worlds/walker.yaml"/>
  <arg name="mission" default="$(find andabata_bringup)/test/missions/straight_25m.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="1"/>
  <arg name="synchronous" default="false"/>
  <arg name="out" default="."/>
  <arg name="record" default="false"/>
  <include file="$(find andabata_bringup)/launch/mission.launch" pass_all_args="true"/>
  <param name="/steering_node/near_field/enabled" value="false"/>
</launch>
