<!-- mission.launch with steering_node's near-field layer off: the "before" of the walker world
     (andabata_navigation README, "Near field"). run_mission --launch THIS_FILE --world ... -->
<launch>
  <arg name="world"/>
  <arg name="mission"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="1"/>
  <arg name="synchronous" default="false"/>
  <arg name="out" default="."/>
  <arg name="record" default="false"/>
  <include file="$(find andabata_bringup)/launch/mission.launch" pass_all_args="true"/>
  <param name="/steering_node/near_field/enabled" value="false"/>
</launch>
