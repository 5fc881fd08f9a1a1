#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace andabata_perception
{

// The parts of a sensor_msgs/LaserScan the projection needs (SI units, radians, seconds).
struct LaserScanData
{
  double angle_min = 0.0;
  double angle_max = 0.0;  // angle of the last beam
  double angle_increment = 0.0;
  double time_increment = 0.0;  // time between two beams
  double range_min = 0.0;
  double range_max = 0.0;
  std::vector<float> ranges;
};

struct ProjectedPoint
{
  Eigen::Vector3f position;  // in the target (levelled) frame
  int beam;                  // index into LaserScanData::ranges
};

// Duration from the first to the last beam of a scan.
double scanDuration(const LaserScanData& scan);

// What is wrong with a scan before it is projected, or "" when nothing is: non-finite or
// zero angle_increment, non-finite angles, times or range limits, a negative time_increment,
// range_min >= range_max, or a ranges array whose size differs from the number of beams
// between angle_min and angle_max ((angle_max - angle_min) / angle_increment + 1, to within
// half a beam), or finite negative ranges (a range is a distance; -Inf is REP 117's "too
// close"). NaN ranges are not an error here (REP 117: an erroneous measurement of one beam).
// `kind`, if given, gets the field at fault ("angles", "angle_increment", "time_increment",
// "range_limits", "size", "negative_ranges") so that a node can throttle each kind of error on
// its own.
std::string checkScan(const LaserScanData& scan, std::string* kind = nullptr);

// Number of NaN ranges (REP 117: erroneous measurements).
int countNanRanges(const LaserScanData& scan);

// REP 117: the scanner saw nothing along the beam (+Inf, or beyond range_max). NaN (erroneous)
// and -Inf / below range_min (too close) are not "no return".
inline bool isNoReturn(float range, double range_max)
{
  return range > range_max;  // false for NaN
}

// Origin and unit direction of beam i in the target frame, with the same interpolated pose
// projectScan uses for it.
void beamRay(const LaserScanData& scan, const Eigen::Isometry3d& target_from_sensor_first,
             const Eigen::Isometry3d& target_from_sensor_last, int i, Eigen::Vector3d& origin,
             Eigen::Vector3d& direction);

// Beam i lies at angle_min + i * angle_increment in the x-y plane of the sensor frame
// (REP 117 layout). Every beam is transformed with its own pose, interpolated between the
// sensor pose at the first beam and at the last beam (linear in position, slerp in
// orientation) -- the high-fidelity projection of laser_geometry: the scanner spins and the
// robot moves while one 2D scan is taken. Ranges that are NaN, infinite, below range_min or
// above range_max are dropped (no return). Appends to `out`.
void projectScan(const LaserScanData& scan, const Eigen::Isometry3d& target_from_sensor_first,
                 const Eigen::Isometry3d& target_from_sensor_last, std::vector<ProjectedPoint>& out);

// Pose between a and b at fraction t in [0, 1].
Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t);

}  // namespace andabata_perception
