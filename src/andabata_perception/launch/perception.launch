<launch>
  <!-- Perception pipeline: scan -> points/levelled -> points/features -> points/classified.
       By default the two C++ stages run as nodelets in one manager so clouds are passed without
       copies; nodelets:=false starts them as standalone nodes instead. -->
  <arg name="manager" default="perception_manager"/>
  <arg name="nodelets" default="true"/>
  <arg name="expect_labels" default="false"/>
  <!-- Training: publish every candidate feature instead of the configured three. -->
  <arg name="all_features" default="false"/>
  <arg name="classifier" default="true"/>

  <rosparam file="$(find andabata_perception)/config/perception.yaml" command="load"/>
  <param name="scan_assembler/expect_labels" value="$(arg expect_labels)"/>
  <rosparam if="$(arg all_features)" file="$(find andabata_perception)/config/all_features.yaml"
            command="load"/>

  <!-- respawn (issue 15): a stage that dies comes back after 2 s (wall); the loaders exit with
       their manager (bond) and so reload into the new one. Meanwhile the steering stops: no map
       (map_timeout), and in sync mode the simulator holds its clock until the next map. -->
  <group if="$(arg nodelets)">
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"
          respawn="true" respawn_delay="2">
      <param name="num_worker_threads" value="2"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="scan_assembler"
          args="load andabata_perception/ScanAssembler $(arg manager)" output="screen"
          respawn="true" respawn_delay="2"/>
    <node pkg="nodelet" type="nodelet" name="feature_extractor"
          args="load andabata_perception/FeatureExtractor $(arg manager)" output="screen"
          respawn="true" respawn_delay="2"/>
  </group>
  <group unless="$(arg nodelets)">
    <node pkg="andabata_perception" type="scan_assembler" name="scan_assembler" output="screen"/>
    <node pkg="andabata_perception" type="feature_extractor" name="feature_extractor" output="screen"/>
  </group>
  <node if="$(arg classifier)" pkg="andabata_perception" type="traversability_classifier_node.py"
        name="traversability_classifier" output="screen" respawn="true" respawn_delay="2"/>
</launch>
