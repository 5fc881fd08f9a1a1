#pragma once

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <andabata_msgs/ScanLabels.h>
#include <diagnostic_updater/publisher.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "andabata_perception/half_turn_assembly.h"
#include "andabata_perception/half_turn_grouper.h"
#include "andabata_perception/node_diagnostics.h"
#include "andabata_perception/no_return_regions.h"

namespace andabata_perception
{

// ROS wrapper: scan + joint_states + TF -> points/levelled, points/no_return and
// points/range_image, one of each per half turn of the spinning joint, every beam transformed
// into the gravity-aligned fixed frame at its own time. Throws std::runtime_error naming the
// parameter when one is missing or out of range.
class ScanAssembler
{
public:
  ScanAssembler(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void scanCallback(const sensor_msgs::LaserScan::ConstPtr& scan);
  void labelsCallback(const andabata_msgs::ScanLabels::ConstPtr& labels);
  void jointCallback(const sensor_msgs::JointState::ConstPtr& joints);
  void timerCallback(const ros::WallTimerEvent&);
  // Processes the pending scans whose TF and joint angle are known; drops those that waited
  // longer than tf_wait_ of wall time. Caller holds mutex_.
  void processPending();
  bool jointAngleAt(const ros::Time& t, double& angle) const;
  void addScan(const sensor_msgs::LaserScan& scan, const andabata_msgs::ScanLabels* labels);
  // Publishes the assembled half turn if it is complete, then empties it.
  void publishTurn(bool partial_turn);
  // /diagnostics: WARN for a period in which scans were dropped, with the last reason.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_;
  ros::Subscriber scan_sub_, labels_sub_, joint_sub_;
  ros::Publisher cloud_pub_, no_return_pub_, image_pub_;
  ros::WallTimer timer_;  // wall time: scans still complete while a synchronous simulator holds the clock
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;

  std::string fixed_frame_;
  std::string joint_name_;
  // Waits on wall time: late TF or labels are other nodes' processing time, and a simulator
  // running faster than real time would otherwise drop scans a loaded machine delays.
  double tf_wait_;       // s, wall
  bool expect_labels_;
  double label_wait_;    // s, wall
  bool publish_partial_;
  int min_scans_;
  int max_scans_;
  NoReturnParams no_return_;

  std::mutex mutex_;
  std::deque<std::pair<sensor_msgs::LaserScan::ConstPtr, ros::WallTime>> pending_;  // scan, received
  std::deque<andabata_msgs::ScanLabels::ConstPtr> labels_;
  std::deque<std::pair<ros::Time, double>> joint_angles_;
  HalfTurnGrouper grouper_;
  HalfTurnAssembly turn_;
  ros::Time turn_stamp_;
  int dropped_scans_ = 0;
  std::map<std::string, ros::WallTime> last_scan_error_;  // kind of fault -> last logged
  ros::Time last_scan_stamp_;
  std::string last_error_;        // why the last scan was dropped
  int dropped_reported_ = 0;      // dropped_scans_ at the last diagnostics update

  NodeDiagnostics diagnostics_;
  double scan_rate_[2], cloud_rate_[2];  // Hz, min and max
  std::unique_ptr<diagnostic_updater::HeaderlessTopicDiagnostic> scan_freq_, cloud_freq_;
};

}  // namespace andabata_perception
