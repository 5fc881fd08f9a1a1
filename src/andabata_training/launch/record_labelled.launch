<!-- Training and diagnosis: the simulator with labels in one world, driven around by a seeded
     wandering driver, the perception nodes and the pose source of the running stack:
       roslaunch andabata_training record_labelled.launch world:=FILE seed:=N output:=F.npz
         [pose:=odometry|ground_truth] [classifier:=false] [labels_output:=F.json] [clouds:=8]
     pose:=odometry (default): navigation's odometry_node (encoders + IMU, noise on) publishes
     TF odom -> base_link, exactly as at runtime: the clouds a model is trained on are levelled
     like the clouds it will label. pose:=ground_truth levels with the simulator's true pose
     instead (ground_truth_tf_relay): only to measure how much of the error the pose causes.
     output: training_recorder writes every candidate feature and the true label per point;
     classifier:=true with labels_output: label_recorder writes the runtime label rates.
     Ground truth used here, and only here: the per-beam labels (the training labels) and
     ground_truth/odom for the driver to notice it is stuck (and for pose:=ground_truth). -->
<launch>
  <!-- train_model.py always passes the world; the default is there for roslaunch-check only -->
  <arg name="world" default="$(find andabata_bullet_sim)/worlds/default.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="output" default=""/>
  <arg name="labels_output" default=""/>
  <arg name="clouds" default="8"/>
  <arg name="pose" default="odometry"/>
  <arg name="classifier" default="false"/>
  <arg name="real_time_factor" default="0"/>
  <!-- diagnosis only: the odometry's attitude filter time constants [s] (0 = raw readings)
       and another model file; empty = the configured ones -->
  <arg name="attitude_tau_roll_pitch" default=""/>
  <arg name="attitude_tau_yaw" default=""/>
  <arg name="model" default=""/>

  <include file="$(find andabata_bringup)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="publish_labels" value="true"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>

  <group if="$(eval pose == 'odometry')">
    <rosparam command="load" file="$(find andabata_description)/config/robot.yaml"/>
    <rosparam command="load" file="$(find andabata_navigation)/config/navigation.yaml"/>
    <node pkg="andabata_navigation" type="odometry_node.py" name="odometry_node" output="screen"/>
    <param if="$(eval attitude_tau_roll_pitch != '')" name="odometry_node/attitude_tau_roll_pitch"
           value="$(arg attitude_tau_roll_pitch)"/>
    <param if="$(eval attitude_tau_yaw != '')" name="odometry_node/attitude_tau_yaw"
           value="$(arg attitude_tau_yaw)"/>
  </group>
  <node if="$(eval pose == 'ground_truth')" pkg="andabata_perception"
        type="ground_truth_tf_relay_node.py" name="ground_truth_tf_relay"/>

  <node pkg="andabata_perception" type="training_driver_node.py" name="training_driver">
    <param name="seed" value="$(arg seed)"/>
  </node>
  <include file="$(find andabata_perception)/launch/perception.launch">
    <arg name="expect_labels" value="true"/>
    <arg name="all_features" value="true"/>
    <arg name="classifier" value="$(arg classifier)"/>
  </include>
  <param if="$(eval model != '')" name="traversability_classifier/model" value="$(arg model)"/>
  <node if="$(eval output != '')" pkg="andabata_perception" type="training_recorder_node.py"
        name="training_recorder" output="screen" required="true">
    <param name="output" value="$(arg output)"/>
    <param name="clouds" value="$(arg clouds)"/>
  </node>
  <group if="$(eval labels_output != '')">
    <rosparam command="load" file="$(find andabata_perception)/config/evaluation.yaml"/>
    <node pkg="andabata_perception" type="label_recorder_node.py" name="label_recorder"
          output="screen" required="true">
      <param name="output" value="$(arg labels_output)"/>
      <param name="clouds" value="$(arg clouds)"/>
    </node>
  </group>
</launch>
