#include "andabata_perception/point_features.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <exception>
#include <memory>

#include <pcl/common/centroid.h>
#include <pcl/common/eigen.h>
#include <pcl/common/point_tests.h>
#include <pcl/filters/experimental/functor_filter.h>
#include <opencv2/imgproc.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace andabata_perception
{

const std::array<std::string, kNumFeatures>& featureNames()
{
  static const std::array<std::string, kNumFeatures> names = {
    "scatterness", "linearness",  "surfaceness",      "normal_verticality",
    "line_verticality", "height_range", "height_above_min", "relative_height", "height_above_sensor",
    "context_height_above_min", "context_height_range" };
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
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

constexpr unsigned bit(Feature f)
{
  return 1u << f;
}
// The features that need every eigenvalue or the first eigenvector.
constexpr unsigned kFullEigen = bit(kScatterness) | bit(kLinearness) | bit(kSurfaceness) | bit(kLineVerticality);
constexpr unsigned kContext = bit(kContextHeightAboveMin) | bit(kContextHeightRange);

// Features of the points `hood` of `cloud`; hood[0] is the query point. Only the features in
// `wanted` are certain to be set; the others may stay 0.
void featuresOf(const Cloud& cloud, const pcl::Indices& hood, float centre_z, unsigned wanted, float* f)
{
  std::fill(f, f + kNumFeatures, 0.0f);
  // Double precision as before the port to PCL: the covariance of points 0.1 m apart at 12 m
  // from the origin would lose digits in float.
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  pcl::computeMeanAndCovarianceMatrix(cloud, hood, cov, mean);  // divides by N, as the numpy reference
  if (wanted & kFullEigen)
  {
    Eigen::Matrix3d vectors;
    Eigen::Vector3d values;
    pcl::eigen33(cov, vectors, values);  // ascending: l3 <= l2 <= l1
    const Eigen::Vector3d ev = values.cwiseMax(0.0);
    const double l1 = ev(2), l2 = ev(1), l3 = ev(0);
    if (l1 > 1e-12)
    {
      f[kScatterness] = static_cast<float>(l3 / l1);
      f[kLinearness] = static_cast<float>((l1 - l2) / l1);
      f[kSurfaceness] = static_cast<float>((l2 - l3) / l1);
    }
    f[kNormalVerticality] = static_cast<float>(std::abs(vectors(2, 0)));
    f[kLineVerticality] = static_cast<float>(std::abs(vectors(2, 2)));
  }
  else if (wanted & bit(kNormalVerticality))
  {
    // Only the normal: PCL's smallest-eigenvector variant, ~10 % of the whole computation
    // cheaper, and on the fixture bit for bit the normal of the full decomposition.
    double l3;
    Eigen::Vector3d normal;
    pcl::eigen33(cov, l3, normal);
    f[kNormalVerticality] = static_cast<float>(std::abs(normal.z()));
  }
  const double z0 = cloud[hood[0]].z;
  double z_min = z0, z_max = z0;
  for (const auto i : hood)
  {
    z_min = std::min<double>(z_min, cloud[i].z);
    z_max = std::max<double>(z_max, cloud[i].z);
  }
  const double range = z_max - z_min;
  f[kHeightRange] = static_cast<float>(range);
  f[kHeightAboveMin] = static_cast<float>(z0 - z_min);
  f[kRelativeHeight] = range > 1e-3 ? static_cast<float>((z0 - z_min) / range) : 0.0f;
  f[kHeightAboveSensor] = static_cast<float>(mean.z() - centre_z);
}

// The context of the points: a horizontal grid of context_cell around the scan centre holds per
// cell the lowest point and the highest point below the scan centre (a canopy the robot passes
// under is no obstacle); erode / dilate take the lowest and highest over the square of cells
// within context_radius. Linear in the points, and the grid (~100 x 100 cells) costs well under
// a millisecond.
class ContextGrid
{
public:
  ContextGrid(const Cloud& cloud, const pcl::Indices& finite, const Eigen::Vector3f& centre,
              const FeatureParams& params)
    : cell_(params.context_cell)
  {
    const int reach = std::max(1, static_cast<int>(std::lround(params.context_radius / cell_)));
    const double half = params.max_range + params.context_radius;
    size_ = static_cast<int>(std::ceil(2.0 * half / cell_));
    x0_ = centre.x() - half;
    y0_ = centre.y() - half;
    low_ = cv::Mat(size_, size_, CV_32F, cv::Scalar(FLT_MAX));
    high_ = cv::Mat(size_, size_, CV_32F, cv::Scalar(-FLT_MAX));
    int row, col;
    for (const auto i : finite)
    {
      const pcl::PointXYZ& p = cloud[i];
      if (!cellOf(p.x, p.y, row, col))
        continue;
      float& l = low_.at<float>(row, col);
      l = std::min(l, p.z);
      if (p.z < centre.z())
      {
        float& h = high_.at<float>(row, col);
        h = std::max(h, p.z);
      }
    }
    const cv::Mat square = cv::Mat::ones(2 * reach + 1, 2 * reach + 1, CV_8U);
    cv::erode(low_, low_, square);  // the border counts as empty: +FLT_MAX for erode, -FLT_MAX for dilate
    cv::dilate(high_, high_, square);
  }

  // The context features of a point of the cloud within max_range (always on the grid).
  void features(FeaturePoint& p) const
  {
    int row, col;
    if (!cellOf(p.x, p.y, row, col))
      return;
    const float lowest = low_.at<float>(row, col);  // <= p.z: the point is in its own cell
    p.feature[kContextHeightAboveMin] = p.z - lowest;
    p.feature[kContextHeightRange] = std::max(high_.at<float>(row, col), p.z) - lowest;
  }

private:
  bool cellOf(float x, float y, int& row, int& col) const
  {
    col = static_cast<int>(std::floor((x - x0_) / cell_));
    row = static_cast<int>(std::floor((y - y0_) / cell_));
    return row >= 0 && row < size_ && col >= 0 && col < size_;
  }

  double cell_, x0_, y0_;
  int size_;
  cv::Mat low_, high_;
};

}  // namespace

std::array<float, kNumFeatures> neighbourhoodFeatures(const std::vector<Eigen::Vector3f>& neighbourhood,
                                                      float centre_z)
{
  std::array<float, kNumFeatures> f{};
  if (neighbourhood.empty())
    return f;
  Cloud cloud;
  pcl::Indices hood;
  for (const auto& p : neighbourhood)
  {
    hood.push_back(static_cast<pcl::index_t>(cloud.size()));
    cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  featuresOf(cloud, hood, centre_z, ~0u, f.data());
  return f;
}

FeatureResult computeFeatures(const Cloud::ConstPtr& cloud, const Eigen::Vector3f& centre, const FeatureParams& params)
{
  FeatureResult result;
  if (!cloud || cloud->empty())
    return result;
  const int k = std::max(1, params.neighbours);
  const double max_range_sq = params.max_range * params.max_range;

  // NaN / Inf removal and the range cut as PCL filters over indices: the search index gets every
  // finite point (those beyond max_range still serve as neighbours), the output the finite
  // points within max_range, in input order. is_dense is not trusted (it comes from a message).
  auto finite = std::make_shared<pcl::Indices>();
  using Keep = pcl::experimental::FilterFunction<pcl::PointXYZ>;
  pcl::experimental::FunctionFilter<pcl::PointXYZ> finite_filter(
      Keep([](const Cloud& c, pcl::index_t i) { return pcl::isXYZFinite(c[i]); }));
  finite_filter.setInputCloud(cloud);
  finite_filter.filter(*finite);
  result.non_finite = static_cast<int>(cloud->size() - finite->size());
  // The search index is built (one thread: nanoflann's build is serial) while the other thread
  // makes the output points and fills the context grid.
  const bool searchable = static_cast<int>(finite->size()) >= k + 1;
  NeighbourSearch search(params.search_backend, params.octree_resolution);
  std::unique_ptr<ContextGrid> context;
  std::exception_ptr error[2];  // an exception may not leave an OpenMP block: rethrown after it
#ifdef _OPENMP
  const int threads = params.threads > 0 ? params.threads : omp_get_max_threads();
#endif
#pragma omp parallel sections num_threads(threads)
  {
#pragma omp section
    try
    {
      if (searchable)
        search.setInputCloud(cloud, finite);
    }
    catch (...)
    {
      error[0] = std::current_exception();
    }
#pragma omp section
    try
    {
      pcl::experimental::FunctionFilter<pcl::PointXYZ> range_filter(Keep([&](const Cloud& c, pcl::index_t i) {
        return static_cast<double>((c[i].getVector3fMap() - centre).squaredNorm()) < max_range_sq;
      }));
      range_filter.setInputCloud(cloud);
      range_filter.setIndices(finite);
      range_filter.filter(result.index);
      const int n = static_cast<int>(result.index.size());
      result.points.resize(n);  // value-initialised: features 0, valid 0
      for (int j = 0; j < n; ++j)
      {
        const pcl::PointXYZ& p = (*cloud)[result.index[j]];
        result.points[j].x = p.x;
        result.points[j].y = p.y;
        result.points[j].z = p.z;
      }
      if (searchable && (params.wanted & kContext))
        context.reset(new ContextGrid(*cloud, *finite, centre, params));
    }
    catch (...)
    {
      error[1] = std::current_exception();
    }
  }
  for (const auto& e : error)
    if (e)
      std::rethrow_exception(e);
  result.points.header = cloud->header;
  const int n = static_cast<int>(result.index.size());
  if (n == 0 || !searchable)
    return result;

#pragma omp parallel num_threads(threads) if (n > 256)
  {
    pcl::Indices found;
    std::vector<float> sqr_distances;
    pcl::Indices hood;
    hood.reserve(k + 1);
#pragma omp for schedule(dynamic, 512)  // dynamic: a core taken by another process does not hold back half the points
    for (int j = 0; j < n; ++j)
    {
      const pcl::index_t q = result.index[j];
      // k + 1: the query point is its own nearest neighbour (at distance 0).
      const int count = search.nearestWithin((*cloud)[q], k + 1, params.search_radius, found, sqr_distances);
      hood.assign(1, q);
      bool self_seen = false;
      for (int m = 0; m < count; ++m)
      {
        if (!self_seen && found[m] == q)
        {
          self_seen = true;  // the query point itself (an exact duplicate of it still counts)
          continue;
        }
        if (static_cast<int>(hood.size()) <= k)
          hood.push_back(found[m]);
      }
      if (static_cast<int>(hood.size()) - 1 < k)
        continue;  // indefinite: fewer than k neighbours within the search radius
      featuresOf(*cloud, hood, centre.z(), params.wanted, result.points[j].feature);
      result.points[j].valid = 1;
      if (context)
        context->features(result.points[j]);
    }
  }
  return result;
}

}  // namespace andabata_perception
