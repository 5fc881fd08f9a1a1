#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <diagnostic_updater/publisher.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "andabata_perception/node_diagnostics.h"
#include "andabata_perception/point_features.h"

namespace andabata_perception
{

// ROS wrapper: points/levelled -> points/features (x, y, z, the configured features as
// FLOAT32, `valid` UINT8, and `label` UINT32 when the input has it), for the points within
// max_range of the scan centre (the sensor origin in TF at the cloud's stamp).
class FeatureExtractor
{
public:
  // Throws std::invalid_argument (after a ROS_FATAL naming it) for a missing or bad parameter.
  FeatureExtractor(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& cloud);
  void dropped(const std::string& why);  // counts a dropped cloud for /diagnostics
  // /diagnostics: WARN for a period in which clouds were dropped, with the last reason.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_;
  ros::Subscriber cloud_sub_;
  ros::Publisher features_pub_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::string sensor_frame_;
  double tf_wait_;  // s
  int max_points_;  // a larger points/levelled cloud is dropped
  FeatureParams params_;
  std::vector<int> feature_ids_;  // which features to publish

  NodeDiagnostics diagnostics_;
  double rate_[2];  // Hz, min and max of points/features
  std::unique_ptr<diagnostic_updater::HeaderlessTopicDiagnostic> out_freq_;
  ros::Timer diagnostics_timer_;
  std::mutex diagnostics_mutex_;
  int dropped_ = 0, dropped_reported_ = 0;
  std::string last_error_;
};

}  // namespace andabata_perception
