<!-- Odometry drift on the short mission: simulator (default natural world, the mission's start
     pose), navigation, send_mission, and an oracle classified cloud from the world file instead
     of perception. Evaluation only (reads ground truth).
     roslaunch src/andabata_navigation/bench/odometry_drift.launch out:=$PWD/drift.json -->
<launch>
  <arg name="out"/>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="mission" default="$(find andabata_bringup)/missions/short.yaml"/>
  <arg name="real_time_factor" default="0"/>
  <arg name="seed" default="0"/>
  <include file="$(find andabata_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <include file="$(find andabata_bringup)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
  </include>
  <node pkg="andabata_navigation" type="send_mission_node.py" name="mission_client"
        args="$(arg mission)" output="screen"/>
  <node pkg="andabata_navigation" type="drift_mission.py" name="drift_mission" required="true"
        output="screen">
    <param name="out" value="$(arg out)"/>
    <param name="world" value="$(arg world)"/>
  </node>
</launch>
