<!-- Odometry drift on a short mission: simulator (flat world), navigation, one waypoint ~25 m
     away, empty classified clouds instead of perception. Evaluation only.
     roslaunch src/andabata_navigation/bench/odometry_drift.launch out:=$PWD/drift.json -->
<launch>
  <arg name="out"/>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="mission" default="$(dirname)/short_mission.yaml"/>
  <arg name="real_time_factor" default="0"/>
  <arg name="seed" default="0"/>
  <include file="$(find andabata_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <include file="$(find andabata_navigation)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
  </include>
  <node pkg="andabata_navigation" type="send_mission.py" name="mission_client"
        args="$(arg mission)" output="screen"/>
  <node pkg="andabata_navigation" type="drift_mission.py" name="drift_mission" required="true"
        output="screen">
    <param name="out" value="$(arg out)"/>
  </node>
</launch>
