#include "andabata_perception/no_return_regions.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace andabata_perception
{

std::string checkNoReturnParams(const NoReturnParams& p)
{
  std::ostringstream why;
  if (!(p.min_depression >= 0.0 && p.min_depression < M_PI / 2.0))
    why << "min_depression " << p.min_depression << " rad must lie in [0, pi/2)";
  else if (!(p.max_distance > 0.0) || !std::isfinite(p.max_distance))
    why << "max_distance " << p.max_distance << " m must be > 0";
  else if (!(p.ground_radius > 0.0) || !std::isfinite(p.ground_radius))
    why << "ground_radius " << p.ground_radius << " m must be > 0";
  else if (p.min_ground_points < 1)
    why << "min_ground_points " << p.min_ground_points << " must be >= 1";
  else if (p.open_rows < 1 || p.open_cols < 1)
    why << "open_rows " << p.open_rows << " / open_cols " << p.open_cols << " px must be >= 1";
  else if (p.min_pixels < 1)
    why << "min_pixels " << p.min_pixels << " must be >= 1";
  return why.str();
}

bool groundHeightNear(const pcl::PointCloud<pcl::PointXYZL>& cloud, const Eigen::Vector3d& centre, double radius,
                      int min_points, double& height)
{
  std::vector<float> z;
  const double r2 = radius * radius;
  for (const auto& p : cloud.points)
  {
    const double dx = p.x - centre.x();
    const double dy = p.y - centre.y();
    if (dx * dx + dy * dy <= r2 && p.z < centre.z())
      z.push_back(p.z);
  }
  if (static_cast<int>(z.size()) < min_points)
    return false;
  auto mid = z.begin() + z.size() / 2;
  std::nth_element(z.begin(), mid, z.end());
  height = *mid;
  return true;
}

NoReturnRegions findNoReturnRegions(const HalfTurnAssembly& turn, const NoReturnParams& params)
{
  NoReturnRegions out;
  const int rows = turn.rows();
  const int cols = turn.beams();
  out.candidates = cv::Mat::zeros(rows, cols, CV_8UC1);
  out.mask = cv::Mat::zeros(rows, cols, CV_8UC1);
  if (rows == 0 || cols == 0)
    return out;
  out.ground_known = groundHeightNear(turn.cloud(), turn.sensorCentre(), params.ground_radius,
                                      params.min_ground_points, out.ground_height);
  if (!out.ground_known)
    return out;

  // Expected ground hit of every no-return beam aimed low enough (CV_32FC3, x y z).
  const cv::Mat no_return = turn.noReturnMask();
  cv::Mat hits(rows, cols, CV_32FC3, cv::Scalar::all(0.0));
  const LaserScanData& layout = turn.layout();
  const double max_rise = -std::sin(params.min_depression);  // direction z must be below this
  const double max_d2 = params.max_distance * params.max_distance;
  for (int r = 0; r < rows; ++r)
  {
    const RowPose& pose = turn.rowPoses()[r];
    const Eigen::Quaterniond q_first(pose.first.rotation());
    const Eigen::Quaterniond q_last(pose.last.rotation());
    const uint8_t* none = no_return.ptr<uint8_t>(r);
    uint8_t* cand = out.candidates.ptr<uint8_t>(r);
    cv::Vec3f* hit = hits.ptr<cv::Vec3f>(r);
    for (int c = 0; c < cols; ++c)
    {
      if (!none[c])
        continue;
      const double t = cols > 1 ? double(c) / (cols - 1) : 0.0;
      const double angle = layout.angle_min + c * layout.angle_increment;
      const Eigen::Vector3d dir = q_first.slerp(t, q_last) * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      if (!(dir.z() < max_rise))
        continue;
      const Eigen::Vector3d origin = (1.0 - t) * pose.first.translation() + t * pose.last.translation();
      const double s = (out.ground_height - origin.z()) / dir.z();  // ray length to the ground plane
      if (!(s > 0.0))
        continue;  // the sensor is below the expected ground
      const Eigen::Vector3d p = origin + s * dir;
      const double dx = p.x() - origin.x();
      const double dy = p.y() - origin.y();
      if (dx * dx + dy * dy > max_d2)
        continue;
      cand[c] = 255;
      hit[c] = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
    }
  }

  cv::Mat opened;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(params.open_cols, params.open_rows));
  cv::morphologyEx(out.candidates, opened, cv::MORPH_OPEN, kernel);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(opened, labels, stats, centroids, 8, CV_32S);
  std::vector<uint8_t> keep(n, 0);
  for (int k = 1; k < n; ++k)  // 0 is the background
    if (stats.at<int>(k, cv::CC_STAT_AREA) >= params.min_pixels)
    {
      keep[k] = 1;
      ++out.regions;
    }
  for (int r = 0; r < rows; ++r)
  {
    const int* lab = labels.ptr<int>(r);
    const cv::Vec3f* hit = hits.ptr<cv::Vec3f>(r);
    uint8_t* m = out.mask.ptr<uint8_t>(r);
    for (int c = 0; c < cols; ++c)
      if (keep[lab[c]])
      {
        m[c] = 255;
        out.points.emplace_back(hit[c][0], hit[c][1], hit[c][2]);
      }
  }
  return out;
}

}  // namespace andabata_perception
