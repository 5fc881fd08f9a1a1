<!-- mission.launch with a YAML overlay loaded over navigation.yaml: andabata_tune's trials
     (run_mission - -launch THIS overlay:=FILE). The overlay has navigation.yaml's layout (one
     section per node); being loaded after it, its values win. -->
<launch>
  <arg name="overlay"/>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="mission" default="$(find andabata_bringup)/missions/three_waypoints.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="1"/>
  <arg name="synchronous" default="false"/>
  <arg name="publish_labels" default="false"/>
  <arg name="out" default="."/>
  <arg name="record" default="false"/>
  <arg name="client" default="true"/>

  <include file="$(find andabata_bringup)/launch/mission.launch" pass_all_args="true"/>
  <rosparam command="load" file="$(arg overlay)"/>
</launch>
