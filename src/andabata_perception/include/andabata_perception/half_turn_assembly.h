#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>
#include <opencv2/core.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "andabata_perception/scan_projection.h"

namespace andabata_perception
{

// Sensor pose at the first and at the last beam of one 2D scan (one row of the range image).
struct RowPose
{
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  Eigen::Isometry3d first;
  Eigen::Isometry3d last;
};

// One half turn of the spinning scanner being assembled, 2D scan by 2D scan: the levelled
// cloud (every beam with its own pose) and the same data as an organized range image
// (row = 2D scan in arrival order, column = beam).
class HalfTurnAssembly
{
public:
  // `unlabelled`: the label of points whose scan had no labels (PointLabel NONE; the core
  // does not include ROS messages).
  explicit HalfTurnAssembly(uint32_t unlabelled = 0) : unlabelled_(unlabelled) {}

  // Empties it for the next half turn.
  void clear();

  // Appends one 2D scan (checkScan passed) as the next row. `labels` holds one PointLabel per
  // beam or is null (points get `unlabelled` once another scan of the turn had labels). Returns false,
  // adds nothing and says why in `error` when the scan's beam layout (count, angle_min,
  // angle_increment) differs from the first row's: an image needs equal columns.
  bool addScan(const LaserScanData& scan, const Eigen::Isometry3d& target_from_sensor_first,
               const Eigen::Isometry3d& target_from_sensor_last, const uint8_t* labels, std::string& error);

  int rows() const { return static_cast<int>(poses_.size()); }
  int beams() const { return beams_; }
  bool hasLabels() const { return has_labels_; }
  // Levelled points of every return; `label` is `unlabelled` when the turn has no labels.
  const pcl::PointCloud<pcl::PointXYZL>& cloud() const { return cloud_; }
  // rows() x beams(), CV_32FC1 metres, NaN where the beam gave no valid range (no return,
  // erroneous, too close). A header over this object's data: valid until the next addScan/clear.
  cv::Mat rangeImage() const;
  // rows() x beams(), CV_8UC1, 255 where the scanner reported no return (isNoReturn), else 0.
  cv::Mat noReturnMask() const;
  const std::vector<RowPose, Eigen::aligned_allocator<RowPose>>& rowPoses() const { return poses_; }
  // Beam layout of the rows (ranges empty).
  const LaserScanData& layout() const { return layout_; }
  // Mean of the sensor positions of the rows (the scan centre); zero when empty.
  Eigen::Vector3d sensorCentre() const;

private:
  uint32_t unlabelled_;
  int beams_ = 0;
  LaserScanData layout_;
  bool has_labels_ = false;
  pcl::PointCloud<pcl::PointXYZL> cloud_;
  std::vector<float> ranges_;        // row-major, NaN = no valid range
  std::vector<uint8_t> no_return_;   // row-major, 255 = no return
  std::vector<RowPose, Eigen::aligned_allocator<RowPose>> poses_;
  std::vector<ProjectedPoint> projected_;  // scratch
};

}  // namespace andabata_perception
