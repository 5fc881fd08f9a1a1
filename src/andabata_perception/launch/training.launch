<!-- Training only: records labelled feature clouds of the C++ nodes in one simulated world.
     roslaunch andabata_perception training.launch world:=FILE seed:=N output:=FILE.npz [clouds:=6]
     Ground truth is used twice, only here: ground_truth/odom stands in for the navigation
     odometry (TF odom -> base_link) and drives the robot around; the per-beam labels become
     the points' `label`. Ends by itself once `clouds` 3D scans are recorded. -->
<launch>
  <arg name="world"/>
  <arg name="seed" default="0"/>
  <arg name="output"/>
  <arg name="clouds" default="6"/>
  <arg name="real_time_factor" default="0"/>

  <include file="$(find andabata_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="publish_labels" value="true"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <node pkg="andabata_perception" type="ground_truth_tf_relay_node.py" name="ground_truth_tf_relay"/>
  <node pkg="andabata_perception" type="training_driver_node.py" name="training_driver">
    <param name="seed" value="$(arg seed)"/>
  </node>
  <include file="$(find andabata_perception)/launch/perception.launch">
    <arg name="expect_labels" value="true"/>
    <arg name="all_features" value="true"/>
    <arg name="classifier" value="false"/>
  </include>
  <node pkg="andabata_perception" type="training_recorder_node.py" name="training_recorder" output="screen"
        required="true">
    <param name="output" value="$(arg output)"/>
    <param name="clouds" value="$(arg clouds)"/>
  </node>
</launch>
