<!-- A whole simulated mission, headless: simulator, perception, navigation, the mission client
     and, with record:=true, rosbag record of the sensor topics (and of the stack's outputs, for
     comparing a playback) into $(arg out)/mission.bag.
     run_mission starts this on a private master and follows the mission; by hand:
       roslaunch andabata_bringup mission.launch mission:=$(rospack find andabata_bringup)/missions/short.yaml -->
<launch>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="mission" default="$(find andabata_bringup)/missions/three_waypoints.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="1"/>
  <!-- Synchronous: the simulator holds its clock after each half turn (and a short run-on)
       until navigation has built the first map of that 3D scan, so outcomes do not depend on
       the machine's load (andabata_bullet_sim README, sim.yaml sync). -->
  <arg name="synchronous" default="false"/>
  <arg name="publish_labels" default="false"/>
  <arg name="out" default="."/>
  <arg name="record" default="false"/>
  <arg name="client" default="true"/>
  <!-- navigation parameters loaded over navigation.yaml (andabata_tune's best_overlay.yaml) -->
  <arg name="nav_overlay" default=""/>
  <!-- a fault schedule (YAML, andabata_bringup/faults.py): the sensor topics then reach the stack
       through fault_injector, which drops, delays, corrupts them and kills nodes on schedule -->
  <arg name="faults" default=""/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find andabata_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="synchronous" value="$(arg synchronous)"/>
    <!-- the last stage to come up (the classifier loads its forest first) and the map itself;
         with faults, the injector's relays too (no sensor message before they are up) -->
    <arg name="sync_wait_for" value="$(eval 'points/classified traversability_map'
        + (' scan joint_states imu/data imu/mag gps/fix' if faults else ''))"/>
    <arg name="publish_labels" value="$(arg publish_labels)"/>
    <arg name="sensor_prefix" value="$(eval 'faults/in/' if faults else '')"/>
  </include>
  <node if="$(eval faults != '')" name="fault_injector" pkg="andabata_bringup"
        type="fault_injector_node.py" output="screen" required="true">
    <param name="schedule_file" value="$(arg faults)"/>
    <rosparam param="topics">[scan, joint_states, imu/data, imu/mag, gps/fix]</rosparam>
  </node>
  <include file="$(find andabata_bringup)/launch/perception.launch"/>
  <include file="$(find andabata_bringup)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="nav_overlay" value="$(arg nav_overlay)"/>
  </include>

  <include if="$(arg client)" file="$(find andabata_bringup)/launch/mission_client.launch">
    <arg name="mission" value="$(arg mission)"/>
  </include>

  <!-- Sensors (what the real robot's drivers publish) plus ground truth and the stack's outputs
       (playback.launch plays the sensors alone);
       /clock and /tf are not recorded: playback makes its own from the bag and the odometry. -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="rosbag_record"
        args="-O $(arg out)/mission.bag --lz4 scan joint_states imu/data imu/mag gps/fix
              ground_truth/odom ground_truth/collisions ground_truth/scan_labels
              points/classified traversability_map motion_direction odom cmd_vel
              faults/origin"/>
</launch>
