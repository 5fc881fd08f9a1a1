#include "andabata_perception/scan_projection.h"

#include <cmath>

namespace andabata_perception
{

double scanDuration(const LaserScanData& scan)
{
  if (scan.ranges.size() < 2)
    return 0.0;
  return scan.time_increment * static_cast<double>(scan.ranges.size() - 1);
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
