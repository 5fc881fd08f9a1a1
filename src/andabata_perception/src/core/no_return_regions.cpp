#include "andabata_perception/no_return_regions.h"

#include <algorithm>
#include <cmath>
#include <deque>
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
  else if (!(p.fit_length > 0.0) || !std::isfinite(p.fit_length))
    why << "fit_length " << p.fit_length << " m must be > 0";
  else if (p.min_fit_points < 2)
    why << "min_fit_points " << p.min_fit_points << " must be >= 2";
  else if (!(p.max_ground_slope >= 0.0 && p.max_ground_slope < M_PI / 2.0))
    why << "max_ground_slope " << p.max_ground_slope << " rad must lie in [0, pi/2)";
  else if (!(p.shore_tolerance > 0.0))
    why << "shore_tolerance " << p.shore_tolerance << " m must be > 0";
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

namespace
{
// Least-squares line z = a + b h through the last returns of a walk along one 2D scan, those
// within `length` (horizontal) of the newest one, and at least the last `min_points`.
class GroundLine
{
public:
  GroundLine(double length, int min_points) : length_(length), min_points_(min_points) {}
  void clear()
  {
    points_.clear();
    fitted_ = false;
  }
  int size() const { return static_cast<int>(points_.size()); }
  void add(double h, double z)
  {
    fitted_ = false;
    points_.emplace_back(h, z);
    // far out, at grazing incidence, the returns lie far apart: keep min_points of them anyway
    while (static_cast<int>(points_.size()) > min_points_ && points_.front().first < h - length_)
      points_.pop_front();
  }
  // Fits once per change: a run of no-return beams reuses the line.
  bool fit(double& a, double& b)
  {
    if (!fitted_)
    {
      ok_ = fitNow(a_, b_);
      fitted_ = true;
    }
    a = a_;
    b = b_;
    return ok_;
  }

private:
  bool fitNow(double& a, double& b) const
  {
    const double n = double(points_.size());
    double sh = 0.0, sz = 0.0;
    for (const auto& p : points_)
    {
      sh += p.first;
      sz += p.second;
    }
    const double mh = sh / n, mz = sz / n;
    double shh = 0.0, shz = 0.0;
    for (const auto& p : points_)
    {
      shh += (p.first - mh) * (p.first - mh);
      shz += (p.first - mh) * (p.second - mz);
    }
    if (!(shh > 1e-6 * n))
      return false;  // the returns stand above each other: a face, no ground
    b = shz / shh;
    a = mz - b * mh;
    return true;
  }

  double length_;
  int min_points_;
  bool fitted_ = false, ok_ = false;
  double a_ = 0.0, b_ = 0.0;
  std::deque<std::pair<double, double>> points_;  // (h, z)
};
}  // namespace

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

  // Expected ground hit of every no-return beam aimed low enough (CV_32FC3, x y z).
  const cv::Mat no_return = turn.noReturnMask();
  const cv::Mat image = turn.rangeImage();
  cv::Mat hits(rows, cols, CV_32FC3, cv::Scalar::all(0.0));
  const LaserScanData& layout = turn.layout();
  const double max_rise = -std::sin(params.min_depression);  // direction z must be below this
  const double max_slope = std::tan(params.max_ground_slope);
  std::vector<Eigen::Vector3d> dirs(cols), origins(cols), in_sensor(cols);
  for (int c = 0; c < cols; ++c)
  {
    const double angle = layout.angle_min + c * layout.angle_increment;
    in_sensor[c] = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
  }
  GroundLine line(params.fit_length, params.min_fit_points);
  for (int r = 0; r < rows; ++r)
  {
    // The beam directions of one 2D scan turn by ~0.02 rad from its first to its last beam:
    // blending the two rotated directions (and normalising) is the slerp to ~1e-4 rad, at a
    // fraction of its cost (this loop sees every pixel).
    const RowPose& pose = turn.rowPoses()[r];
    const Eigen::Matrix3d r_first = pose.first.linear();
    const Eigen::Matrix3d r_last = pose.last.linear();
    for (int c = 0; c < cols; ++c)
    {
      const double t = cols > 1 ? double(c) / (cols - 1) : 0.0;
      dirs[c] = ((1.0 - t) * (r_first * in_sensor[c]) + t * (r_last * in_sensor[c])).normalized();
      origins[c] = (1.0 - t) * pose.first.translation() + t * pose.last.translation();
    }
    const float* range = image.ptr<float>(r);
    const uint8_t* none = no_return.ptr<uint8_t>(r);
    uint8_t* cand = out.candidates.ptr<uint8_t>(r);
    cv::Vec3f* hit = hits.ptr<cv::Vec3f>(r);

    // The beams of the current gap that should have met the ground: candidates only once a
    // return beyond the gap lies on the same ground line (the far shore of a puddle). A gap
    // that no return closes, or closes far off the line, is the shadow of a crest or the end
    // of what the scanner can see, not a hole.
    std::vector<int> gap;
    double gap_a = 0.0, gap_b = 0.0;
    // Judges beam c against the ground seen so far on this walk (closer ground first).
    auto visit = [&](int c) {
      const Eigen::Vector3d& d = dirs[c];
      const Eigen::Vector3d& o = origins[c];
      const double horizontal = std::hypot(d.x(), d.y());
      if (std::isfinite(range[c]))
      {
        const Eigen::Vector3d p = o + double(range[c]) * d;
        const double h = range[c] * horizontal;
        if (!gap.empty() && std::abs(p.z() - (gap_a + gap_b * h)) <= params.shore_tolerance)
          for (const int g : gap)
            cand[g] = 255;
        gap.clear();
        line.add(h, p.z());
        return;
      }
      if (!none[c] || horizontal < 1e-9)
        return;
      // Ground ahead: the line through the returns just before the gap, if it looks like
      // ground; with none yet, the turn's ground plane.
      double a, b;
      if (line.size() >= params.min_fit_points)
      {
        if (!line.fit(a, b) || std::abs(b) > max_slope)
          return;  // the returns before the gap are no ground (an obstacle's face)
      }
      else if (out.ground_known)
      {
        a = out.ground_height;
        b = 0.0;
      }
      else
        return;
      // Beam: z = o.z + k h; ground: z = a + b h (h horizontal distance from o).
      const double k = d.z() / horizontal;
      if (!(k - b < 0.0))
        return;  // the beam does not descend onto the ground (it runs above a falling slope)
      const double h = (a - o.z()) / (k - b);
      if (!(h > 0.0) || h > params.max_distance)
        return;
      const Eigen::Vector3d p = o + (h / horizontal) * d;
      gap.push_back(c);
      gap_a = a;
      gap_b = b;
      hit[c] = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
    };

    // Each run of beams below the horizon is walked outwards from its lowest beam, so that the
    // reference ground is always the nearer ground (both halves of the fan, any mounting).
    for (int c = 0; c < cols;)
    {
      if (!(dirs[c].z() < max_rise))
      {
        ++c;
        continue;
      }
      int end = c;
      int lowest = c;
      while (end < cols && dirs[end].z() < max_rise)
      {
        if (dirs[end].z() < dirs[lowest].z())
          lowest = end;
        ++end;
      }
      line.clear();
      gap.clear();
      for (int i = lowest; i < end; ++i)
        visit(i);
      line.clear();
      gap.clear();
      for (int i = lowest; i >= c; --i)
        visit(i);
      gap.clear();
      c = end;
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
