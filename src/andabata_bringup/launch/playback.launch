<!-- Plays a bag recorded by mission.launch (record:=true) through perception and navigation,
     without the simulator: rosbag play publishes /clock from the bag.
       roslaunch andabata_bringup playback.launch bag:=results/demo/mission.bag
     The stack's recorded outputs stay in the bag (they are not replayed) so that the live and
     the replayed results can be compared on the same topics. -->
<launch>
  <arg name="bag"/>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="mission" default="$(find andabata_bringup)/missions/three_waypoints.yaml"/>
  <arg name="rate" default="1"/>
  <arg name="delay" default="3"/>
  <arg name="client" default="true"/>
  <!-- navigation parameters loaded over navigation.yaml (andabata_tune's best_overlay.yaml) -->
  <arg name="nav_overlay" default=""/>
  <arg name="play_args" default=""/>  <!-- more rosbag play options, e.g. -\-loop -->

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find andabata_description)/urdf/andabata.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <include file="$(find andabata_bringup)/launch/perception.launch"/>
  <include file="$(find andabata_bringup)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="nav_overlay" value="$(arg nav_overlay)"/>
  </include>
  <include if="$(arg client)" file="$(find andabata_bringup)/launch/mission_client.launch">
    <arg name="mission" value="$(arg mission)"/>
  </include>

  <!-- rosbag play once the classifier and the navigator publish (the forest may take 30 s) -->
  <node pkg="andabata_bringup" type="play_when_ready" name="rosbag_play"
        args="points/classified traversability_map --
              --clock --delay=$(arg delay) --rate=$(arg rate) $(arg play_args) $(arg bag)
              --topics scan joint_states imu/data imu/mag gps/fix ground_truth/odom
                     ground_truth/scan_labels"/>
</launch>
