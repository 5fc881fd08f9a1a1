<!-- Evaluation only: the simulator (noise on) in a world, TF odom -> base_link from ground
     truth and the seeded wandering driver (as training.launch), the C++ perception nodes, and
     no_return_survey.py, which logs where the NO_RETURN points fell and ends the launch.
     roslaunch andabata_training no_return_survey.launch world:=FILE seed:=N [half_turns:=30] -->
<launch>
  <!-- always given; the default is there for roslaunch-check only -->
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="half_turns" default="30"/>
  <arg name="real_time_factor" default="2.0"/>
  <include file="$(find andabata_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <node pkg="andabata_perception" type="ground_truth_tf_relay_node.py" name="ground_truth_tf_relay"/>
  <node pkg="andabata_perception" type="training_driver_node.py" name="training_driver">
    <param name="seed" value="$(arg seed)"/>
  </node>
  <include file="$(find andabata_perception)/launch/perception.launch">
    <arg name="classifier" value="false"/>
  </include>
  <node pkg="andabata_training" type="no_return_survey.py" name="no_return_survey" output="screen"
        required="true">
    <param name="world" value="$(arg world)"/>
    <param name="half_turns" value="$(arg half_turns)"/>
  </node>
</launch>
