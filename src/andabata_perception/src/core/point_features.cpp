#include "andabata_perception/point_features.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace andabata_perception
{

const std::array<std::string, kNumFeatures>& featureNames()
{
  static const std::array<std::string, kNumFeatures> names = {
    "scatterness", "linearness",  "surfaceness",      "normal_verticality",
    "line_verticality", "height_range", "height_above_min", "relative_height", "height_above_sensor" };
  return names;
}

int featureIndex(const std::string& name)
{
  const auto& names = featureNames();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

namespace
{

// nanoflann dataset adaptor over the finite input points. nanoflann rather than PCL's
// KdTreeFLANN: on a 49,000-point scan its k-NN queries took half the time (bench/README).
struct PointSet
{
  std::vector<Eigen::Vector3f> pts;
  size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(size_t i, size_t dim) const { return pts[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const
  {
    return false;
  }
};
#if NANOFLANN_VERSION < 0x150
const nanoflann::SearchParams kSearchParams;
#else
const nanoflann::SearchParameters kSearchParams;
#endif
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointSet>, PointSet, 3, uint32_t>;

// Features from the first `count` points of `pts`; pts[0] is the query point.
std::array<float, kNumFeatures> featuresOf(const Eigen::Vector3f* pts, int count, float centre_z)
{
  std::array<float, kNumFeatures> f{};
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double z_min = pts[0].z(), z_max = pts[0].z();
  for (int i = 0; i < count; ++i)
  {
    mean += pts[i].cast<double>();
    z_min = std::min<double>(z_min, pts[i].z());
    z_max = std::max<double>(z_max, pts[i].z());
  }
  mean /= count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < count; ++i)
  {
    const Eigen::Vector3d d = pts[i].cast<double>() - mean;
    cov.noalias() += d * d.transpose();
  }
  cov /= count;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  // Ascending eigenvalues: l3 <= l2 <= l1.
  const Eigen::Vector3d ev = solver.eigenvalues().cwiseMax(0.0);
  const double l1 = ev(2), l2 = ev(1), l3 = ev(0);
  if (l1 > 1e-12)
  {
    f[kScatterness] = static_cast<float>(l3 / l1);
    f[kLinearness] = static_cast<float>((l1 - l2) / l1);
    f[kSurfaceness] = static_cast<float>((l2 - l3) / l1);
  }
  f[kNormalVerticality] = static_cast<float>(std::abs(solver.eigenvectors()(2, 0)));
  f[kLineVerticality] = static_cast<float>(std::abs(solver.eigenvectors()(2, 2)));
  const double range = z_max - z_min;
  f[kHeightRange] = static_cast<float>(range);
  f[kHeightAboveMin] = static_cast<float>(pts[0].z() - z_min);
  f[kRelativeHeight] = range > 1e-3 ? static_cast<float>((pts[0].z() - z_min) / range) : 0.0f;
  f[kHeightAboveSensor] = static_cast<float>(mean.z() - centre_z);
  return f;
}

}  // namespace

std::array<float, kNumFeatures> neighbourhoodFeatures(const std::vector<Eigen::Vector3f>& neighbourhood,
                                                      float centre_z)
{
  if (neighbourhood.empty())
    return {};
  return featuresOf(neighbourhood.data(), static_cast<int>(neighbourhood.size()), centre_z);
}

FeatureResult computeFeatures(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& centre,
                              const FeatureParams& params)
{
  FeatureResult result;
  const int k = std::max(1, params.neighbours);
  const double max_range_sq = params.max_range * params.max_range;
  const float radius_sq = static_cast<float>(params.search_radius * params.search_radius);

  PointSet cloud;
  cloud.pts.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
  {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite())
      continue;
    cloud.pts.push_back(p);
    if ((p - centre).squaredNorm() < max_range_sq)
      result.index.push_back(static_cast<int>(i));
  }
  const int n = static_cast<int>(result.index.size());
  result.features.assign(n, std::array<float, kNumFeatures>{});
  result.valid.assign(n, 0);
  if (n == 0 || static_cast<int>(cloud.pts.size()) < k + 1)
    return result;

  const KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));  // builds the index

#ifdef _OPENMP
  const int threads = params.threads > 0 ? params.threads : omp_get_max_threads();
#endif
#pragma omp parallel num_threads(threads) if (n > 256)
  {
    std::vector<uint32_t> nn_index(k + 1);
    std::vector<float> nn_dist(k + 1);
    std::vector<Eigen::Vector3f> hood(k + 1);
#pragma omp for schedule(dynamic, 512)  // dynamic: a core taken by another process does not hold back half the points
    for (int j = 0; j < n; ++j)
    {
      const Eigen::Vector3f& p = points[result.index[j]];
      // k + 1: the query point is its own nearest neighbour (at distance 0). Seeding the
      // worst distance with the search radius prunes the tree walk to the radius.
      nanoflann::KNNResultSet<float, uint32_t> found_set(k + 1);
      found_set.init(nn_index.data(), nn_dist.data());
      nn_dist[k] = radius_sq;
      tree.findNeighbors(found_set, p.data(), kSearchParams);
      const size_t found = found_set.size();
      int count = 1;
      hood[0] = p;
      bool self_seen = false;
      for (size_t m = 0; m < found; ++m)
      {
        if (nn_dist[m] > radius_sq)
          continue;  // cannot happen with the seeding above; kept in case nanoflann changes it
        const Eigen::Vector3f& q = cloud.pts[nn_index[m]];
        if (!self_seen && q == p)
        {
          self_seen = true;  // the query point itself (an exact duplicate of it still counts)
          continue;
        }
        if (count <= k)
          hood[count++] = q;
      }
      if (count - 1 < k)
        continue;  // indefinite: fewer than k neighbours within the search radius
      result.features[j] = featuresOf(hood.data(), count, centre.z());
      result.valid[j] = 1;
    }
  }
  return result;
}

}  // namespace andabata_perception
