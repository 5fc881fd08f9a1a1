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
  double min_depression = 0.05;    // rad: a beam must aim at least this far below the horizon
  double max_distance = 4.0;       // m: horizontal distance from the beam's origin to its expected ground hit
  double fit_length = 1.0;         // m: the ground ahead of a gap is the line through the returns of the same
                                   // 2D scan within this horizontal distance before it...
  int min_fit_points = 5;          // ...and at least this many of the last ones (the first ones: wait for them)...
  double max_ground_slope = 0.35;  // rad: ...and it is no steeper than this (else: an obstacle, no ground)
  double shore_tolerance = 0.3;    // m: a gap counts only if a later return of the scan lies this close
                                   // (in height) to the ground line (a far shore; not a crest's shadow)
  double ground_radius = 3.0;      // m: without such returns, the turn's ground plane: median z of the returns
  int min_ground_points = 200;     // this close to the scan centre and below it, if at least this many
  int open_rows = 3;               // px: opening kernel height (2D scans), removes dropouts narrower than this
  int open_cols = 3;               // px: opening kernel width (beams)
  int min_pixels = 40;             // px: smallest connected region (8-connected) that is reported
};

// What is wrong with the parameters, or "" when they are usable.
std::string checkNoReturnParams(const NoReturnParams& params);

struct NoReturnRegions
{
  bool ground_known = false;
  double ground_height = 0.0;  // m, z of the turn's ground plane in the cloud's frame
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
// min_depression below the horizon that came back with no return (water, very dark ground, a
// drop-off) although, from the beam's own levelled pose, they should have met the ground within
// max_distance (horizontal). The expected ground is local: each 2D scan is walked outwards from
// its lowest beam, and the ground ahead of a beam is the line (height over horizontal distance)
// through the returns just before it in that walk, so a slope falling away (beams that run
// above it to beyond range at grazing incidence) is not a hole; before the first returns of a
// walk, the turn's ground plane (groundHeightNear) stands in. A gap counts only when a later
// return of the same walk lies within shore_tolerance of that ground (the far shore): a gap
// that stays open, or is closed far below the line, is the shadow of a crest. Isolated dropouts (grazing
// incidence, noise) are removed by a morphological opening (open_rows x open_cols); what is
// left is kept only as 8-connected regions of at least min_pixels. `params` must pass
// checkNoReturnParams.
NoReturnRegions findNoReturnRegions(const HalfTurnAssembly& turn, const NoReturnParams& params);

}  // namespace andabata_perception
