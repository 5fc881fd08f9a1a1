#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "andabata_perception/feature_point.h"
#include "andabata_perception/neighbour_search.h"

namespace andabata_perception
{

// Field names used in clouds and in the model, in Feature order.
const std::array<std::string, kNumFeatures>& featureNames();
// Index of a feature name, or -1.
int featureIndex(const std::string& name);

struct FeatureParams
{
  int neighbours = 5;          // k nearest neighbours (the point itself not counted)
  double search_radius = 0.5;  // neighbours must lie within this distance (m)
  double max_range = 12.0;     // only points closer than this to the scan centre (m)
  int threads = 0;             // OpenMP threads, 0 = OpenMP default
  SearchBackend search_backend = SearchBackend::kNanoflann;
  double octree_resolution = 0.1;  // leaf voxel side of the octree backend (m)
  double context_radius = 1.0;     // context features: the square of grid cells this far around (m)...
  double context_cell = 0.25;      // ...of cells this wide (m)
  // Bit f set: compute Feature f. The others may be left 0 (the feature extractor publishes
  // only the configured features, and the normal alone is cheaper than every eigenvector).
  unsigned wanted = ~0u;
};

struct FeatureResult
{
  pcl::Indices index;                     // input index of every point within max_range, ascending
  pcl::PointCloud<FeaturePoint> points;   // parallel to index: x, y, z, features, valid (label left 0)
  int non_finite = 0;                     // input points ignored for non-finite coordinates
};

// One search index over all finite points (points beyond max_range still serve as neighbours,
// and as context); features for every point within max_range of `centre`. Points with non-finite coordinates
// are ignored, whatever the cloud's is_dense says.
FeatureResult computeFeatures(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const Eigen::Vector3f& centre,
                              const FeatureParams& params);

// Features of one neighbourhood (the query point first; the context features, which need the
// whole cloud, stay 0); exposed for the unit tests.
std::array<float, kNumFeatures> neighbourhoodFeatures(const std::vector<Eigen::Vector3f>& neighbourhood,
                                                      float centre_z = 0.0f);

}  // namespace andabata_perception
