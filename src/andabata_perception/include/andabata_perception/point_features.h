#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace andabata_perception
{

// Candidate per-point features, computed from the covariance of a point and its k nearest
// neighbours (eigenvalues l1 >= l2 >= l3, eigenvectors e1, e2, e3 = normal) and from the
// heights of that neighbourhood in the levelled (gravity-aligned) frame.
enum Feature : int
{
  kScatterness = 0,     // l3 / l1: 1 for an isotropic blob
  kLinearness,          // (l1 - l2) / l1: 1 for a line
  kSurfaceness,         // (l2 - l3) / l1: 1 for a plane
  kNormalVerticality,   // |e3_z|: 1 for horizontal ground, 0 for a wall
  kLineVerticality,     // |e1_z|: 1 for a vertical scan line (wall, trunk), 0 for a ground line
  kHeightRange,         // max z - min z of the neighbourhood (m)
  kHeightAboveMin,      // z - min z of the neighbourhood (m)
  kRelativeHeight,      // (z - min z) / (max z - min z), 0 when the range is below 1 mm
  kHeightAboveSensor,   // mean z of the neighbourhood - z of the scan centre (m): tells a canopy
                        // overhead, locally as smooth as the ground, from the ground
  kNumFeatures
};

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
};

struct FeatureResult
{
  std::vector<int> index;  // input index of every point within max_range, ascending
  std::vector<std::array<float, kNumFeatures>> features;  // parallel to index
  std::vector<uint8_t> valid;  // 0 = indefinite: fewer than k neighbours within the radius
};

// One kd-tree over all points (points beyond max_range still serve as neighbours); features
// for every point within max_range of `centre`. Points with non-finite coordinates are ignored.
FeatureResult computeFeatures(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& centre,
                              const FeatureParams& params);

// Features of one neighbourhood (the query point first); exposed for the unit tests.
std::array<float, kNumFeatures> neighbourhoodFeatures(const std::vector<Eigen::Vector3f>& neighbourhood,
                                                      float centre_z = 0.0f);

}  // namespace andabata_perception
