<!-- The simulated Andabata, headless: pybullet world + sensors + robot_state_publisher.
     roslaunch andabata_bringup sim.launch [world:=FILE] [real_time_factor:=1] [publish_labels:=false]
     [synchronous:=false] [mission:=FILE (its start pose overrides the world's)] -->
<launch>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="publish_labels" default="false"/>
  <arg name="synchronous" default="false"/>
  <!-- synchronous: the clock starts once these topics have publishers (the stack is up) -->
  <arg name="sync_wait_for" default=""/>
  <arg name="mission" default=""/>
  <arg name="seed" default="0"/>
  <!-- where the sensor topics go: "" = straight to the stack; "faults/in/" = through the
       fault injector (mission.launch faults:=FILE) -->
  <arg name="sensor_prefix" default=""/>

  <param name="use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find andabata_description)/urdf/andabata.urdf"/>

  <node name="bullet_sim" pkg="andabata_bullet_sim" type="bullet_sim_node.py" output="screen"
        required="true">
    <remap from="scan" to="$(arg sensor_prefix)scan"/>
    <remap from="joint_states" to="$(arg sensor_prefix)joint_states"/>
    <remap from="imu/data" to="$(arg sensor_prefix)imu/data"/>
    <remap from="imu/mag" to="$(arg sensor_prefix)imu/mag"/>
    <remap from="gps/fix" to="$(arg sensor_prefix)gps/fix"/>
    <param name="world" value="$(arg world)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="publish_labels" value="$(arg publish_labels)"/>
    <param name="synchronous" value="$(arg synchronous)"/>
    <param name="sync_wait_for" value="$(arg sync_wait_for)"/>
    <param name="mission" value="$(arg mission)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <!-- joint_states arrive at 100 Hz of sim time; TF at 50 Hz is enough (the only moving frame
       anyone looks up is the scanner's, turning at a constant rate: interpolation is exact) and
       halves what every TF listener deserialises. -->
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
    <param name="publish_frequency" value="50.0"/>
  </node>
</launch>
