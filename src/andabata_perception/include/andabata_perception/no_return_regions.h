#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "andabata_perception/half_turn_assembly.h"

namespace andabata_perception
{

// Tuning of the no-return detection (config/perception.yaml, scan_assembler/no_return).
struct NoReturnParams
{
  double min_depression = 0.05;  // rad: a beam must aim at least this far below the horizon
  double max_distance = 4.0;     // m: horizontal distance from the beam's origin to its expected ground hit
  double ground_radius = 3.0;    // m: ground height = median z of the returns this close (horizontally) to the scan centre...
  int min_ground_points = 200;   // ...and below it, if there are at least this many; else no detection
  int open_rows = 3;             // px: opening kernel height (2D scans), removes dropouts narrower than this
  int open_cols = 3;             // px: opening kernel width (beams)
  int min_pixels = 40;           // px: smallest connected region (8-connected) that is reported
};

// What is wrong with the parameters, or "" when they are usable.
std::string checkNoReturnParams(const NoReturnParams& params);

struct NoReturnRegions
{
  bool ground_known = false;
  double ground_height = 0.0;  // m, z of the expected ground in the cloud's frame
  cv::Mat candidates;          // CV_8UC1: 255 = no return where the beam should have met the ground
  cv::Mat mask;                // CV_8UC1: candidates after the opening, in regions of >= min_pixels
  int regions = 0;             // connected regions kept
  // Expected ground hit of every pixel of `mask` (row-major order), in the cloud's frame.
  std::vector<Eigen::Vector3f> points;
};

// Median z of the points within `radius` (horizontal) of `centre` and below it; false when
// fewer than `min_points` are.
bool groundHeightNear(const pcl::PointCloud<pcl::PointXYZL>& cloud, const Eigen::Vector3d& centre, double radius,
                      int min_points, double& height);

// No-return regions of a half turn, found in its range image: beams aimed at least
// min_depression below the horizon whose ray, from the beam's own levelled pose, meets the
// plane z = ground height within max_distance (horizontal) and that came back with no return
// (water, very dark ground, a drop-off). Isolated dropouts (grazing incidence, noise) are
// removed by a morphological opening (open_rows x open_cols); what is left is kept only as
// 8-connected regions of at least min_pixels. `params` must pass checkNoReturnParams.
NoReturnRegions findNoReturnRegions(const HalfTurnAssembly& turn, const NoReturnParams& params);

}  // namespace andabata_perception
