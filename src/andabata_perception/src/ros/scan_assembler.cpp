#include "andabata_perception/scan_assembler.h"

#include <cmath>

#include <andabata_msgs/PointLabel.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_eigen/tf2_eigen.h>

#include "andabata_perception/scan_projection.h"

namespace andabata_perception
{

namespace
{
template <typename T>
T requiredParam(const ros::NodeHandle& pnh, const std::string& name, const T& fallback)
{
  T value;
  if (!pnh.getParam(name, value))
  {
    ROS_WARN_STREAM(pnh.getNamespace() << ": parameter '" << name << "' not set, using " << fallback
                                       << " (load config/perception.yaml)");
    return fallback;
  }
  return value;
}
}  // namespace

ScanAssembler::ScanAssembler(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), tf_buffer_(ros::Duration(30.0)), tf_listener_(tf_buffer_, nh)
{
  fixed_frame_ = requiredParam<std::string>(pnh, "fixed_frame", "odom");
  joint_name_ = requiredParam<std::string>(pnh, "joint_name", "laser_rotation");
  tf_wait_ = requiredParam(pnh, "tf_wait", 1.0);
  expect_labels_ = requiredParam(pnh, "expect_labels", false);
  label_wait_ = requiredParam(pnh, "label_wait", 1.0);
  publish_partial_ = requiredParam(pnh, "publish_partial", false);
  min_scans_ = requiredParam(pnh, "min_scans", 10);
  if (tf_wait_ <= 0.0 || label_wait_ < 0.0 || min_scans_ < 1)
  {
    ROS_ERROR("scan_assembler: tf_wait must be > 0, label_wait >= 0, min_scans >= 1; using 1 s, 1 s, 10");
    tf_wait_ = 1.0;
    label_wait_ = 1.0;
    min_scans_ = 10;
  }

  cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points/levelled", 2);
  scan_sub_ = nh_.subscribe("scan", 400, &ScanAssembler::scanCallback, this);
  joint_sub_ = nh_.subscribe("joint_states", 400, &ScanAssembler::jointCallback, this);
  labels_sub_ = nh_.subscribe("ground_truth/scan_labels", 400, &ScanAssembler::labelsCallback, this);
  // Retries scans waiting for TF that arrived after them. On wall time: a synchronous simulator
  // holds its clock until this scan is mapped, and a sim-time timer would stand still with it.
  timer_ = nh_.createWallTimer(ros::WallDuration(0.02), &ScanAssembler::timerCallback, this);
}

void ScanAssembler::scanCallback(const sensor_msgs::LaserScan::ConstPtr& scan)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!last_scan_stamp_.isZero() && scan->header.stamp < last_scan_stamp_)
  {
    ROS_WARN("scan_assembler: scan stamp went backwards (sim restart or bag loop): starting over");
    pending_.clear();
    labels_.clear();
    joint_angles_.clear();
    tf_buffer_.clear();
    grouper_.reset();
    cloud_ = LabelledPoints();
    cloud_scans_ = 0;
  }
  last_scan_stamp_ = scan->header.stamp;
  if (scan->ranges.empty())
  {
    ROS_WARN_THROTTLE(5.0, "scan_assembler: scan with no ranges dropped");
    return;
  }
  pending_.emplace_back(scan, ros::WallTime::now());
  processPending();
}

void ScanAssembler::labelsCallback(const andabata_msgs::ScanLabels::ConstPtr& labels)
{
  std::lock_guard<std::mutex> lock(mutex_);
  labels_.push_back(labels);
  while (labels_.size() > 400)
    labels_.pop_front();
  processPending();
}

void ScanAssembler::jointCallback(const sensor_msgs::JointState::ConstPtr& joints)
{
  std::lock_guard<std::mutex> lock(mutex_);
  for (size_t i = 0; i < joints->name.size() && i < joints->position.size(); ++i)
  {
    if (joints->name[i] != joint_name_)
      continue;
    if (!joint_angles_.empty() && joints->header.stamp < joint_angles_.back().first)
      joint_angles_.clear();
    joint_angles_.emplace_back(joints->header.stamp, joints->position[i]);
    while (joint_angles_.size() > 2000)
      joint_angles_.pop_front();
  }
}

void ScanAssembler::timerCallback(const ros::WallTimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  processPending();
}

bool ScanAssembler::jointAngleAt(const ros::Time& t, double& angle) const
{
  if (joint_angles_.empty() || joint_angles_.back().first < t || joint_angles_.front().first > t)
    return false;
  for (size_t i = 1; i < joint_angles_.size(); ++i)
  {
    const auto& a = joint_angles_[i - 1];
    const auto& b = joint_angles_[i];
    if (b.first < t)
      continue;
    const double span = (b.first - a.first).toSec();
    const double s = span > 0.0 ? (t - a.first).toSec() / span : 0.0;
    angle = a.second + s * std::remainder(b.second - a.second, 2.0 * M_PI);
    return true;
  }
  angle = joint_angles_.back().second;
  return true;
}

void ScanAssembler::processPending()
{
  const ros::WallTime now = ros::WallTime::now();
  while (!pending_.empty())
  {
    const sensor_msgs::LaserScan::ConstPtr scan = pending_.front().first;
    const double waited = (now - pending_.front().second).toSec();
    const ros::Time first = scan->header.stamp;
    const ros::Time last = first + ros::Duration(std::max(0.0, double(scan->time_increment)) * (scan->ranges.size() - 1));
    const bool waited_too_long = waited > tf_wait_;

    const andabata_msgs::ScanLabels* labels = nullptr;
    for (const auto& l : labels_)
      if (l->header.stamp == first)
        labels = l.get();
    if (labels && labels->labels.size() != scan->ranges.size())
    {
      ROS_ERROR_THROTTLE(5.0, "scan_assembler: ScanLabels has %zu labels for %zu beams; ignoring them",
                         labels->labels.size(), scan->ranges.size());
      labels = nullptr;
    }
    double angle = 0.0;
    std::string tf_error;
    const bool have_angle = jointAngleAt(first, angle);
    const bool have_tf = tf_buffer_.canTransform(fixed_frame_, scan->header.frame_id, first, &tf_error) &&
                         tf_buffer_.canTransform(fixed_frame_, scan->header.frame_id, last, &tf_error);
    const bool labels_ready = labels || !expect_labels_ || waited > label_wait_;
    if (!(have_angle && have_tf && labels_ready))
    {
      if (!waited_too_long)
        return;  // wait for TF / joint angle / labels: later data may complete it
      ++dropped_scans_;
      if (!have_tf)
        ROS_WARN_THROTTLE(2.0, "scan_assembler: no TF %s -> %s at %.3f after waiting %.2f s; scan dropped (%d so far): %s",
                          fixed_frame_.c_str(), scan->header.frame_id.c_str(), first.toSec(), tf_wait_,
                          dropped_scans_, tf_error.c_str());
      else if (!have_angle)
        ROS_WARN_THROTTLE(2.0, "scan_assembler: no joint_states for '%s' around %.3f; scan dropped (%d so far)",
                          joint_name_.c_str(), first.toSec(), dropped_scans_);
      pending_.pop_front();
      continue;
    }
    if (expect_labels_ && !labels)
      ROS_WARN_THROTTLE(5.0, "scan_assembler: no ground_truth/scan_labels for the scan at %.3f; points get label NONE",
                        first.toSec());

    // A group that began mid-turn (start-up, reset) is not a full 3D scan.
    const bool group_was_partial = grouper_.currentGroupIsPartial();
    if (grouper_.addScan(angle) == HalfTurnGrouper::Event::kNewGroup)
      publishCloud(group_was_partial);
    if (cloud_scans_ == 0)
    {
      cloud_stamp_ = first;
      cloud_.xyz.clear();
      cloud_.label.clear();
      cloud_has_labels_ = false;
    }
    addScan(*scan, labels);
    pending_.pop_front();
  }
}

void ScanAssembler::addScan(const sensor_msgs::LaserScan& scan, const andabata_msgs::ScanLabels* labels)
{
  const ros::Time first = scan.header.stamp;
  const ros::Time last = first + ros::Duration(std::max(0.0, double(scan.time_increment)) * (scan.ranges.size() - 1));
  Eigen::Isometry3d pose_first, pose_last;
  try
  {
    pose_first = tf2::transformToEigen(tf_buffer_.lookupTransform(fixed_frame_, scan.header.frame_id, first));
    pose_last = tf2::transformToEigen(tf_buffer_.lookupTransform(fixed_frame_, scan.header.frame_id, last));
  }
  catch (const tf2::TransformException& e)
  {
    ++dropped_scans_;
    ROS_WARN_THROTTLE(2.0, "scan_assembler: TF lookup failed, scan dropped: %s", e.what());
    return;
  }
  LaserScanData data;
  data.angle_min = scan.angle_min;
  data.angle_increment = scan.angle_increment;
  data.time_increment = std::max(0.0f, scan.time_increment);
  data.range_min = scan.range_min;
  data.range_max = scan.range_max;
  data.ranges = scan.ranges;
  std::vector<ProjectedPoint> projected;
  projectScan(data, pose_first, pose_last, projected);

  if (labels && !cloud_has_labels_)
  {
    cloud_.label.assign(cloud_.xyz.size(), andabata_msgs::PointLabel::NONE);
    cloud_has_labels_ = true;
  }
  for (const auto& p : projected)
  {
    cloud_.xyz.push_back(p.position);
    if (cloud_has_labels_)
      cloud_.label.push_back(labels ? labels->labels[p.beam] : andabata_msgs::PointLabel::NONE);
  }
  ++cloud_scans_;
}

void ScanAssembler::publishCloud(bool partial_turn)
{
  const bool partial = partial_turn || cloud_scans_ < min_scans_;
  if (cloud_scans_ > 0 && (!partial || publish_partial_))
  {
    sensor_msgs::PointCloud2::Ptr msg(new sensor_msgs::PointCloud2);
    std_msgs::Header header;
    header.stamp = cloud_stamp_;
    header.frame_id = fixed_frame_;
    toCloud(cloud_, header, *msg);
    cloud_pub_.publish(msg);
    ROS_DEBUG("scan_assembler: published %zu points from %d scans", cloud_.xyz.size(), cloud_scans_);
  }
  cloud_scans_ = 0;
}

}  // namespace andabata_perception
