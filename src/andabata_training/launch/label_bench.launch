<!-- Evaluation only: mission.launch as a user runs it, plus label_recorder, which compares the
     classifier's label of every point with the simulator's true label, per band of distance
     from the robot, and ends the run after `clouds` 3D scans. andabata_training's
     bench/bench_labels.py runs it through run_mission (its launch option) in test-seed worlds.
     label_recorder reads only points/features (which carries the true label when the simulator
     publishes labels), points/classified and TF; no stack node reads the truth. -->
<launch>
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="mission" default="$(find andabata_bringup)/missions/three_waypoints.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="1"/>
  <arg name="synchronous" default="true"/>
  <arg name="publish_labels" default="true"/>
  <arg name="out" default="."/>
  <arg name="record" default="false"/>
  <arg name="output"/>
  <arg name="clouds" default="20"/>
  <!-- before/after comparisons only: the odometry's attitude filter time constants [s]
       (0 = raw readings) and another model file; empty = the configured ones -->
  <arg name="attitude_tau_roll_pitch" default=""/>
  <arg name="attitude_tau_yaw" default=""/>
  <arg name="model" default=""/>
  <!-- validation only: also record the compared clouds (levelled, every candidate feature, true
       labels) to this npz, in the format of the training recordings, so that thresholds and
       features can be chosen offline on the clouds of the closed loop; empty = no recording -->
  <arg name="recording" default=""/>

  <include file="$(find andabata_bringup)/launch/mission.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="synchronous" value="$(arg synchronous)"/>
    <arg name="publish_labels" value="$(arg publish_labels)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="record" value="$(arg record)"/>
  </include>
  <param if="$(eval attitude_tau_roll_pitch != '')" name="odometry_node/attitude_tau_roll_pitch"
         value="$(arg attitude_tau_roll_pitch)"/>
  <param if="$(eval attitude_tau_yaw != '')" name="odometry_node/attitude_tau_yaw"
         value="$(arg attitude_tau_yaw)"/>
  <param if="$(eval model != '')" name="traversability_classifier/model" value="$(arg model)"/>
  <group if="$(eval recording != '')">
    <!-- after mission.launch's perception.yaml: the classifier reads its features by name -->
    <rosparam file="$(find andabata_perception)/config/all_features.yaml" command="load"/>
    <!-- it ends the run once its file is written (label_recorder, done one cloud earlier or
         at the same time, would cut the writing short) -->
    <node pkg="andabata_perception" type="training_recorder_node.py" name="training_recorder"
          output="screen" required="true">
      <param name="output" value="$(arg recording)"/>
      <param name="clouds" value="$(arg clouds)"/>
    </node>
  </group>
  <rosparam command="load" file="$(find andabata_perception)/config/evaluation.yaml"/>
  <node pkg="andabata_perception" type="label_recorder_node.py" name="label_recorder"
        output="screen" required="$(eval recording == '')">
    <param name="output" value="$(arg output)"/>
    <param name="clouds" value="$(arg clouds)"/>
  </node>
</launch>
