<!-- The real Andabata: perception, navigation, robot_state_publisher, no simulator, wall time.
     Start the drivers (README, "Driver contract") beside it, then
       roslaunch andabata_bringup robot.launch scan:=/hokuyo/scan imu:=/android/imu \
         mag:=/android/mag gps:=/fix joint_states:=/motor/joint_states [datum_latitude:=...]
     and send goals: the follow_waypoints action, rviz's "2D Nav Goal" (move_base_simple/goal),
     or a sensor_msgs/NavSatFix on gps_goal. -->
<launch>
  <!-- Driver topics, remapped onto the stack's names. -->
  <arg name="scan" default="scan"/>
  <arg name="imu" default="imu/data"/>
  <arg name="mag" default="imu/mag"/>
  <arg name="gps" default="gps/fix"/>
  <arg name="joint_states" default="joint_states"/>
  <!-- The frames the drivers stamp; one that is not the URDF's link gets an identity alias. -->
  <arg name="laser_frame" default="laser_link"/>
  <arg name="imu_frame" default="imu_link"/>
  <arg name="gps_frame" default="gps_link"/>
  <!-- Joint names in the drivers' joint_states: the scanner's rotating mount (the URDF's
       laser_rotation is renamed to it for robot_state_publisher) and the wheel encoders
       (a list, e.g. [a, b]; empty: navigation.yaml's odometry_node entries, the URDF's). -->
  <arg name="rotation_joint" default="laser_rotation"/>
  <arg name="left_wheel_joints" default=""/>
  <arg name="right_wheel_joints" default=""/>
  <!-- Origin of local (east/north) waypoints [deg]; empty: the first good GPS fix. -->
  <arg name="datum_latitude" default=""/>
  <arg name="datum_longitude" default=""/>
  <!-- Heading: imu (imu/data's orientation) or mag (imu/mag, tilt-compensated); both taken as
       magnetic and turned to true north by the declination [rad, east positive]. Empty:
       navigation.yaml's (imu, 0). -->
  <arg name="yaw_source" default=""/>
  <arg name="magnetic_declination" default=""/>
  <!-- true only to replay a bag with rosbag play clock (the proof without hardware). -->
  <arg name="use_sim_time" default="false"/>
  <arg name="perception" default="true"/>
  <!-- navigation parameters loaded over navigation.yaml (e.g. andabata_tune's best_overlay.yaml) -->
  <arg name="nav_overlay" default=""/>
  <arg name="urdf" default="$(find andabata_description)/urdf/andabata.urdf"/>
  <arg name="robot_config" default="$(find andabata_description)/config/robot.yaml"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <param name="robot_description"
         command="rosrun andabata_bringup urdf_for_drivers $(arg urdf) laser_rotation:=$(arg rotation_joint)"/>
  <rosparam command="load" file="$(arg robot_config)"/>

  <group>
    <remap from="scan" to="$(arg scan)"/>
    <remap from="imu/data" to="$(arg imu)"/>
    <remap from="imu/mag" to="$(arg mag)"/>
    <remap from="gps/fix" to="$(arg gps)"/>
    <remap from="joint_states" to="$(arg joint_states)"/>

    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
      <param name="publish_frequency" value="50.0"/>
    </node>
    <node pkg="andabata_bringup" type="frame_aliases_node.py" name="frame_aliases">
      <rosparam param="aliases" subst_value="true">
        {laser_link: $(arg laser_frame), imu_link: $(arg imu_frame), gps_link: $(arg gps_frame)}
      </rosparam>
    </node>

    <include if="$(arg perception)" file="$(find andabata_perception)/launch/perception.launch"/>
    <param name="scan_assembler/joint_name" value="$(arg rotation_joint)"/>

    <include file="$(find andabata_navigation)/launch/navigation.launch">
      <arg name="load_robot_params" value="false"/>
      <arg name="datum_latitude" value="$(arg datum_latitude)"/>
      <arg name="datum_longitude" value="$(arg datum_longitude)"/>
      <arg name="nav_overlay" value="$(arg nav_overlay)"/>
    </include>
    <!-- Over navigation.yaml only when given: its values are the defaults. -->
    <rosparam if="$(eval left_wheel_joints != '')" param="odometry_node/left_wheel_joints"
              subst_value="true">$(arg left_wheel_joints)</rosparam>
    <rosparam if="$(eval right_wheel_joints != '')" param="odometry_node/right_wheel_joints"
              subst_value="true">$(arg right_wheel_joints)</rosparam>
    <param name="odometry_node/imu_frame" value="$(arg imu_frame)"/>
    <param if="$(eval yaw_source != '')" name="odometry_node/yaw_source"
           value="$(arg yaw_source)"/>
    <param if="$(eval magnetic_declination != '')" name="odometry_node/magnetic_declination"
           type="double" value="$(arg magnetic_declination)"/>
  </group>
</launch>
