<library path="lib/libandabata_perception_nodelets">
  <class name="andabata_perception/ScanAssembler" type="andabata_perception::ScanAssemblerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>scan + joint_states + TF -> points/levelled, one cloud per half turn of the scanner.</description>
  </class>
  <class name="andabata_perception/FeatureExtractor" type="andabata_perception::FeatureExtractorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>points/levelled -> points/features (kNN covariance features, validity flag).</description>
  </class>
</library>
