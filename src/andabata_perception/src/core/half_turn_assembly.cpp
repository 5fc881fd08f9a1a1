#include "andabata_perception/half_turn_assembly.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace andabata_perception
{

void HalfTurnAssembly::clear()
{
  beams_ = 0;
  layout_ = LaserScanData();
  has_labels_ = false;
  cloud_.clear();
  ranges_.clear();
  no_return_.clear();
  poses_.clear();
}

bool HalfTurnAssembly::addScan(const LaserScanData& scan, const Eigen::Isometry3d& first,
                               const Eigen::Isometry3d& last, const uint8_t* labels, std::string& error)
{
  const int n = static_cast<int>(scan.ranges.size());
  if (poses_.empty())
  {
    beams_ = n;
    layout_ = scan;
    layout_.ranges.clear();
  }
  else if (n != beams_ || std::abs(scan.angle_min - layout_.angle_min) > 1e-6 ||
           std::abs(scan.angle_increment - layout_.angle_increment) > 1e-9)
  {
    std::ostringstream why;
    why << "scan of " << n << " beams from " << scan.angle_min << " rad by " << scan.angle_increment
        << " rad does not match the half turn's " << beams_ << " beams from " << layout_.angle_min << " by "
        << layout_.angle_increment;
    error = why.str();
    return false;
  }

  projected_.clear();
  projectScan(scan, first, last, projected_);
  if (labels && !has_labels_)
  {
    for (auto& p : cloud_.points)
      p.label = unlabelled_;
    has_labels_ = true;
  }
  cloud_.points.reserve(cloud_.points.size() + projected_.size());
  for (const auto& p : projected_)
  {
    pcl::PointXYZL q;
    q.x = p.position.x();
    q.y = p.position.y();
    q.z = p.position.z();
    q.label = labels ? labels[p.beam] : unlabelled_;
    cloud_.points.push_back(q);
  }
  cloud_.width = static_cast<uint32_t>(cloud_.points.size());
  cloud_.height = 1;
  cloud_.is_dense = true;

  const float nan = std::numeric_limits<float>::quiet_NaN();
  ranges_.resize(ranges_.size() + n);
  no_return_.resize(no_return_.size() + n);
  float* row = ranges_.data() + ranges_.size() - n;
  uint8_t* none = no_return_.data() + no_return_.size() - n;
  for (int i = 0; i < n; ++i)
  {
    const float r = scan.ranges[i];
    const bool valid = std::isfinite(r) && r >= scan.range_min && r <= scan.range_max;
    row[i] = valid ? r : nan;
    none[i] = isNoReturn(r, scan.range_max) ? 255 : 0;
  }
  poses_.push_back(RowPose{ first, last });
  return true;
}

cv::Mat HalfTurnAssembly::rangeImage() const
{
  if (poses_.empty())
    return cv::Mat(0, beams_, CV_32FC1);
  return cv::Mat(rows(), beams_, CV_32FC1, const_cast<float*>(ranges_.data()));
}

cv::Mat HalfTurnAssembly::noReturnMask() const
{
  if (poses_.empty())
    return cv::Mat(0, beams_, CV_8UC1);
  return cv::Mat(rows(), beams_, CV_8UC1, const_cast<uint8_t*>(no_return_.data()));
}

Eigen::Vector3d HalfTurnAssembly::sensorCentre() const
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : poses_)
    sum += 0.5 * (p.first.translation() + p.last.translation());
  return poses_.empty() ? sum : Eigen::Vector3d(sum / double(poses_.size()));
}

}  // namespace andabata_perception
