#include "andabata_perception/scan_projection.h"

#include <cmath>
#include <sstream>

namespace andabata_perception
{

double scanDuration(const LaserScanData& scan)
{
  if (scan.ranges.size() < 2)
    return 0.0;
  return scan.time_increment * static_cast<double>(scan.ranges.size() - 1);
}

std::string checkScan(const LaserScanData& scan, std::string* kind)
{
  std::ostringstream why;
  std::string what;
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_max) || !std::isfinite(scan.angle_increment))
    why << "non-finite angle_min/angle_max/angle_increment (" << scan.angle_min << ", " << scan.angle_max << ", "
        << scan.angle_increment << ")", what = "angles";
  else if (scan.angle_increment == 0.0)
    why << "angle_increment is 0", what = "angle_increment";
  else if (!std::isfinite(scan.time_increment) || scan.time_increment < 0.0)
    why << "time_increment " << scan.time_increment << " is not a finite number >= 0", what = "time_increment";
  else if (!std::isfinite(scan.range_min) || !std::isfinite(scan.range_max) || scan.range_min >= scan.range_max)
    why << "range_min " << scan.range_min << " / range_max " << scan.range_max << " are not finite with min < max",
        what = "range_limits";
  else
  {
    const double beams = (scan.angle_max - scan.angle_min) / scan.angle_increment + 1.0;
    if (!(beams >= 0.5) || std::abs(beams - double(scan.ranges.size())) > 0.5)
      why << scan.ranges.size() << " ranges, but angle_min " << scan.angle_min << " to angle_max " << scan.angle_max
          << " at angle_increment " << scan.angle_increment << " make " << beams << " beams",
          what = "size";
    else
    {
      // A range is a distance: a negative one is a broken driver, not a beam that saw nothing
      // (below range_min alone it would drop as "too close" and the blind scan read as clear).
      int negative = 0;
      size_t first = 0;
      for (size_t i = 0; i < scan.ranges.size(); ++i)
        if (std::isfinite(scan.ranges[i]) && scan.ranges[i] < 0.0f && negative++ == 0)
          first = i;
      if (negative > 0)
        why << negative << " of " << scan.ranges.size() << " ranges are negative (beam " << first << ": "
            << scan.ranges[first] << " m)",
            what = "negative_ranges";
    }
  }
  if (kind)
    *kind = what;
  return why.str();
}

int countNanRanges(const LaserScanData& scan)
{
  int n = 0;
  for (const float r : scan.ranges)
    n += std::isnan(r) ? 1 : 0;
  return n;
}

void beamRay(const LaserScanData& scan, const Eigen::Isometry3d& first, const Eigen::Isometry3d& last, int i,
             Eigen::Vector3d& origin, Eigen::Vector3d& direction)
{
  const int n = static_cast<int>(scan.ranges.size());
  const double t = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
  const double angle = scan.angle_min + i * scan.angle_increment;
  const Eigen::Vector3d in_sensor(std::cos(angle), std::sin(angle), 0.0);
  const Eigen::Quaterniond q_first(first.rotation());
  const Eigen::Quaterniond q_last(last.rotation());
  direction = q_first.slerp(t, q_last) * in_sensor;
  origin = (1.0 - t) * first.translation() + t * last.translation();
}

Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t)
{
  const Eigen::Quaterniond qa(a.rotation());
  const Eigen::Quaterniond qb(b.rotation());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(t, qb).toRotationMatrix();
  out.translation() = (1.0 - t) * a.translation() + t * b.translation();
  return out;
}

void projectScan(const LaserScanData& scan, const Eigen::Isometry3d& first,
                 const Eigen::Isometry3d& last, std::vector<ProjectedPoint>& out)
{
  const int n = static_cast<int>(scan.ranges.size());
  if (n == 0)
    return;
  const Eigen::Quaterniond q_first(first.rotation());
  const Eigen::Quaterniond q_last(last.rotation());
  const bool moving = !first.isApprox(last, 1e-12);
  out.reserve(out.size() + n);
  for (int i = 0; i < n; ++i)
  {
    const float r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r > scan.range_max)
      continue;
    const double angle = scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector3d in_sensor(r * std::cos(angle), r * std::sin(angle), 0.0);
    Eigen::Vector3d p;
    if (moving && n > 1)
    {
      const double t = static_cast<double>(i) / (n - 1);
      p = q_first.slerp(t, q_last) * in_sensor + (1.0 - t) * first.translation() + t * last.translation();
    }
    else
    {
      p = first * in_sensor;
    }
    out.push_back({p.cast<float>(), i});
  }
}

}  // namespace andabata_perception
