#include "andabata_perception/scan_assembler.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <andabata_msgs/PointLabel.h>
#include <cv_bridge/cv_bridge.h>
#include <pcl/common/io.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>

#include "andabata_perception/node_parameters.h"
#include "andabata_perception/scan_projection.h"

namespace andabata_perception
{

namespace
{
const char* const kNode = "scan_assembler";

LaserScanData toScanData(const sensor_msgs::LaserScan& scan)
{
  LaserScanData data;
  data.angle_min = scan.angle_min;
  data.angle_max = scan.angle_max;
  data.angle_increment = scan.angle_increment;
  data.time_increment = scan.time_increment;
  data.range_min = scan.range_min;
  data.range_max = scan.range_max;
  data.ranges = scan.ranges;
  return data;
}

ros::Time lastBeamTime(const sensor_msgs::LaserScan& scan)
{
  return scan.header.stamp + ros::Duration(scan.time_increment * (scan.ranges.size() - 1));
}
}  // namespace

ScanAssembler::ScanAssembler(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh)
  , tf_buffer_(ros::Duration(30.0))
  , tf_listener_(tf_buffer_, nh)
  , turn_(andabata_msgs::PointLabel::NONE)
  , diagnostics_(nh, pnh, pnh.getNamespace())
{
  fixed_frame_ = requiredParam<std::string>(pnh, kNode, "fixed_frame");
  joint_name_ = requiredParam<std::string>(pnh, kNode, "joint_name");
  tf_wait_ = requiredParam<double>(pnh, kNode, "tf_wait");
  expect_labels_ = requiredParam<bool>(pnh, kNode, "expect_labels");
  label_wait_ = requiredParam<double>(pnh, kNode, "label_wait");
  publish_partial_ = requiredParam<bool>(pnh, kNode, "publish_partial");
  min_scans_ = requiredParam<int>(pnh, kNode, "min_scans");
  max_scans_ = requiredParam<int>(pnh, kNode, "max_scans");
  if (!(tf_wait_ > 0.0) || !(label_wait_ >= 0.0) || min_scans_ < 1 || max_scans_ <= min_scans_)
    throw ParameterError("scan_assembler: tf_wait must be > 0, label_wait >= 0, min_scans >= 1 and "
                             "max_scans > min_scans (config/perception.yaml)");
  no_return_.min_depression = requiredParam<double>(pnh, kNode, "no_return/min_depression");
  no_return_.max_distance = requiredParam<double>(pnh, kNode, "no_return/max_distance");
  no_return_.fit_length = requiredParam<double>(pnh, kNode, "no_return/fit_length");
  no_return_.min_fit_points = requiredParam<int>(pnh, kNode, "no_return/min_fit_points");
  no_return_.max_ground_slope = requiredParam<double>(pnh, kNode, "no_return/max_ground_slope");
  no_return_.shore_tolerance = requiredParam<double>(pnh, kNode, "no_return/shore_tolerance");
  no_return_.ground_radius = requiredParam<double>(pnh, kNode, "no_return/ground_radius");
  no_return_.min_ground_points = requiredParam<int>(pnh, kNode, "no_return/min_ground_points");
  no_return_.open_rows = requiredParam<int>(pnh, kNode, "no_return/open_rows");
  no_return_.open_cols = requiredParam<int>(pnh, kNode, "no_return/open_cols");
  no_return_.min_pixels = requiredParam<int>(pnh, kNode, "no_return/min_pixels");
  const std::string bad = checkNoReturnParams(no_return_);
  if (!bad.empty())
    throw ParameterError("scan_assembler: no_return/" + bad + " (config/perception.yaml)");

  const int window = requiredParam<int>(pnh, kNode, "diagnostics/window");
  const auto readRate = [&](const std::string& name, double* out) {
    const auto rate = requiredParam<std::vector<double>>(pnh, kNode, "diagnostics/" + name);
    if (rate.size() != 2 || !(rate[0] > 0.0 && rate[0] <= rate[1]) || window < 1)
      throw ParameterError("scan_assembler: diagnostics/" + name + " must be [min, max] Hz with 0 < min <= max "
                               "and diagnostics/window >= 1 (config/perception.yaml)");
    out[0] = rate[0];
    out[1] = rate[1];
  };
  readRate("scan_rate", scan_rate_);
  readRate("cloud_rate", cloud_rate_);
  scan_freq_.reset(new diagnostic_updater::HeaderlessTopicDiagnostic(
      "scan", diagnostics_, diagnostic_updater::FrequencyStatusParam(&scan_rate_[0], &scan_rate_[1], 0.1, window)));
  cloud_freq_.reset(new diagnostic_updater::HeaderlessTopicDiagnostic(
      "points/levelled", diagnostics_,
      diagnostic_updater::FrequencyStatusParam(&cloud_rate_[0], &cloud_rate_[1], 0.1, window)));
  diagnostics_.add("assembly", this, &ScanAssembler::diagnose);

  cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points/levelled", 2);
  no_return_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points/no_return", 2);
  image_pub_ = nh_.advertise<sensor_msgs::Image>("points/range_image", 2);
  scan_sub_ = nh_.subscribe("scan", 400, &ScanAssembler::scanCallback, this);
  joint_sub_ = nh_.subscribe("joint_states", 400, &ScanAssembler::jointCallback, this);
  labels_sub_ = nh_.subscribe("ground_truth/scan_labels", 400, &ScanAssembler::labelsCallback, this);
  // Retries scans waiting for TF that arrived after them. On wall time: a synchronous simulator
  // holds its clock until this scan is mapped, and a sim-time timer would stand still with it.
  timer_ = nh_.createWallTimer(ros::WallDuration(0.02), &ScanAssembler::timerCallback, this);
}

void ScanAssembler::scanCallback(const sensor_msgs::LaserScan::ConstPtr& scan)
{
  scan_freq_->tick();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!last_scan_stamp_.isZero() && scan->header.stamp < last_scan_stamp_)
  {
    ROS_WARN("scan_assembler: scan stamp went backwards (sim restart or bag loop): starting over");
    pending_.clear();
    labels_.clear();
    joint_angles_.clear();
    tf_buffer_.clear();
    grouper_.reset();
    turn_.clear();
  }
  last_scan_stamp_ = scan->header.stamp;
  std::string kind;
  const std::string bad = checkScan(toScanData(*scan), &kind);
  if (!bad.empty())
  {
    ++dropped_scans_;
    last_error_ = bad;
    // Throttled per kind of fault, so that one does not hide another.
    ros::WallTime& last = last_scan_error_[kind];
    if (last.isZero() || (ros::WallTime::now() - last).toSec() > 5.0)
    {
      last = ros::WallTime::now();
      ROS_ERROR("scan_assembler: scan at %.3f dropped (%d so far): %s", scan->header.stamp.toSec(), dropped_scans_,
                bad.c_str());
    }
    return;
  }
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
    if (!std::isfinite(joints->position[i]))
    {
      ROS_ERROR_THROTTLE(5.0, "scan_assembler: joint_states position of '%s' is %f; ignored", joint_name_.c_str(),
                         joints->position[i]);
      continue;
    }
    if (!joint_angles_.empty() && joints->header.stamp < joint_angles_.back().first)
      joint_angles_.clear();
    joint_angles_.emplace_back(joints->header.stamp, joints->position[i]);
    while (joint_angles_.size() > 2000)
      joint_angles_.pop_front();
  }
}

void ScanAssembler::timerCallback(const ros::WallTimerEvent&)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    processPending();
  }
  diagnostics_.update();  // publishes every ~diagnostic_period (1 s) of ROS time
}

void ScanAssembler::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (dropped_scans_ > dropped_reported_)
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%d scans dropped, last: %s",
                  dropped_scans_ - dropped_reported_, last_error_.c_str());
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
  dropped_reported_ = dropped_scans_;
  stat.add("dropped scans", dropped_scans_);
  stat.add("last error", last_error_);
  stat.add("pending scans", pending_.size());
  stat.add("2D scans in this half turn", turn_.rows());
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
    const ros::Time last = lastBeamTime(*scan);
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
      last_error_ = !have_tf ? "no TF " + fixed_frame_ + " -> " + scan->header.frame_id + ": " + tf_error :
                               "no joint_states for " + joint_name_;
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
      publishTurn(group_was_partial);
    if (turn_.rows() == 0)
      turn_stamp_ = first;
    if (turn_.rows() >= max_scans_)
    {
      // The joint has not finished the half turn in far more scans than one takes: stalled.
      ROS_ERROR_THROTTLE(5.0, "scan_assembler: %d 2D scans since %.3f and '%s' has not completed the half turn "
                              "(stalled? max_scans %d); those scans are discarded, nothing published until the "
                              "next full half turn",
                         turn_.rows(), turn_stamp_.toSec(), joint_name_.c_str(), max_scans_);
      turn_.clear();
      grouper_.markPartial();
      turn_stamp_ = first;
    }
    addScan(*scan, labels);
    pending_.pop_front();
  }
}

void ScanAssembler::addScan(const sensor_msgs::LaserScan& scan, const andabata_msgs::ScanLabels* labels)
{
  Eigen::Isometry3d pose_first, pose_last;
  try
  {
    pose_first = tf2::transformToEigen(tf_buffer_.lookupTransform(fixed_frame_, scan.header.frame_id, scan.header.stamp));
    pose_last = tf2::transformToEigen(tf_buffer_.lookupTransform(fixed_frame_, scan.header.frame_id, lastBeamTime(scan)));
  }
  catch (const tf2::TransformException& e)
  {
    ++dropped_scans_;
    last_error_ = e.what();
    ROS_WARN_THROTTLE(2.0, "scan_assembler: TF lookup failed, scan dropped: %s", e.what());
    return;
  }
  const LaserScanData data = toScanData(scan);
  const int nan_ranges = countNanRanges(data);
  if (nan_ranges > 0)
    ROS_WARN_THROTTLE(5.0, "scan_assembler: scan at %.3f has %d NaN ranges of %zu (REP 117: erroneous "
                           "measurements): no points there, and not counted as no return",
                      scan.header.stamp.toSec(), nan_ranges, scan.ranges.size());
  std::string error;
  if (!turn_.addScan(data, pose_first, pose_last, labels ? labels->labels.data() : nullptr, error))
  {
    ++dropped_scans_;
    last_error_ = error;
    ROS_ERROR_THROTTLE(5.0, "scan_assembler: scan at %.3f dropped (%d so far): %s", scan.header.stamp.toSec(),
                       dropped_scans_, error.c_str());
  }
}

void ScanAssembler::publishTurn(bool partial_turn)
{
  const int rows = turn_.rows();
  if (rows > 0 && partial_turn && !publish_partial_)
    ROS_INFO("scan_assembler: first half turn (%d 2D scans from %.3f) began mid-turn: not published", rows,
             turn_stamp_.toSec());
  else if (rows > 0 && rows < min_scans_ && !publish_partial_)
    ROS_WARN_THROTTLE(5.0, "scan_assembler: half turn from %.3f has only %d 2D scans (min_scans %d; scans dropped?): "
                           "not published",
                      turn_stamp_.toSec(), rows, min_scans_);
  else if (rows > 0)
  {
    std_msgs::Header header;
    header.stamp = turn_stamp_;
    header.frame_id = fixed_frame_;

    sensor_msgs::PointCloud2::Ptr msg(new sensor_msgs::PointCloud2);
    if (turn_.hasLabels())
      pcl::toROSMsg(turn_.cloud(), *msg);
    else
    {
      pcl::PointCloud<pcl::PointXYZ> xyz;
      pcl::copyPointCloud(turn_.cloud(), xyz);
      pcl::toROSMsg(xyz, *msg);
    }
    msg->header = header;
    cloud_pub_.publish(msg);
    cloud_freq_->tick();

    // The no-return regions (a few ms) after the cloud, off the feature extractor's critical
    // path; the classifier waits for them (no_return_wait) when they come after the features.
    const NoReturnRegions regions = findNoReturnRegions(turn_, no_return_);
    pcl::PointCloud<pcl::PointXYZL> no_return;
    no_return.points.reserve(regions.points.size());
    for (const auto& p : regions.points)
    {
      pcl::PointXYZL q;
      q.x = p.x();
      q.y = p.y();
      q.z = p.z();
      q.label = andabata_msgs::PointLabel::NO_RETURN;
      no_return.points.push_back(q);
    }
    no_return.width = static_cast<uint32_t>(no_return.points.size());
    no_return.height = 1;
    no_return.is_dense = true;
    sensor_msgs::PointCloud2::Ptr no_return_msg(new sensor_msgs::PointCloud2);
    pcl::toROSMsg(no_return, *no_return_msg);
    no_return_msg->header = header;
    no_return_pub_.publish(no_return_msg);

    if (image_pub_.getNumSubscribers() > 0)
      image_pub_.publish(cv_bridge::CvImage(header, sensor_msgs::image_encodings::TYPE_32FC1,
                                            turn_.rangeImage()).toImageMsg());
    ROS_DEBUG("scan_assembler: published %zu points from %d scans, %zu no-return points in %d regions",
              turn_.cloud().size(), rows, no_return.size(), regions.regions);
  }
  turn_.clear();
}

}  // namespace andabata_perception
