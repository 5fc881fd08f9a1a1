#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "andabata_perception/point_features.h"

using namespace andabata_perception;

namespace
{
std::vector<Eigen::Vector3f> grid(const Eigen::Vector3f& origin, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
                                  int nu, int nv, double noise, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, float(noise));
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
      pts.push_back(origin + i * u + j * v + Eigen::Vector3f(n(rng), n(rng), n(rng)));
  return pts;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr cloudOf(const std::vector<Eigen::Vector3f>& pts)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : pts)
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return cloud;
}

FeatureResult computeFeatures(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3f& centre,
                              const FeatureParams& params)
{
  return andabata_perception::computeFeatures(cloudOf(pts), centre, params);
}

// Median of one feature over the valid points.
float median(const FeatureResult& r, Feature f)
{
  std::vector<float> v;
  for (size_t j = 0; j < r.index.size(); ++j)
    if (r.points[j].valid)
      v.push_back(r.points[j].feature[f]);
  EXPECT_FALSE(v.empty());
  if (v.empty())
    return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The classified point nearest to (x, y, z); it must be valid.
const FeaturePoint& pointAt(const FeatureResult& r, float x, float y, float z)
{
  size_t best = 0;
  float best_d = INFINITY;
  for (size_t j = 0; j < r.points.size(); ++j)
  {
    const auto& p = r.points[j];
    const float d = (Eigen::Vector3f(p.x, p.y, p.z) - Eigen::Vector3f(x, y, z)).squaredNorm();
    if (d < best_d)
      best_d = d, best = j;
  }
  EXPECT_LT(best_d, 0.01f) << "no point near " << x << ", " << y << ", " << z;
  EXPECT_TRUE(r.points[best].valid);
  return r.points[best];
}

FeatureParams params()
{
  FeatureParams p;
  p.neighbours = 5;
  p.search_radius = 0.5;
  p.max_range = 12.0;
  return p;
}
}  // namespace

TEST(PointFeatures, NamesRoundTrip)
{
  for (int i = 0; i < kNumFeatures; ++i)
    EXPECT_EQ(featureIndex(featureNames()[i]), i);
  EXPECT_EQ(featureIndex("no_such_feature"), -1);
}

TEST(PointFeatures, PlaneIsSurfaceLike)
{
  const auto pts = grid({ 1, 1, 0 }, { 0.05f, 0, 0 }, { 0, 0.05f, 0 }, 40, 40, 0.002, 1);
  const auto r = computeFeatures(pts, Eigen::Vector3f::Zero(), params());
  // Surfaceness dominates (five neighbours on a square grid are not isotropic in the plane).
  EXPECT_GT(median(r, kSurfaceness), 0.45);
  EXPECT_GT(median(r, kSurfaceness), median(r, kLinearness));
  EXPECT_LT(median(r, kScatterness), 0.05);
  EXPECT_GT(median(r, kNormalVerticality), 0.95);
}

TEST(PointFeatures, LineIsLinear)
{
  const auto pts = grid({ 1, 1, 0 }, { 0.03f, 0, 0 }, { 0, 0, 0 }, 200, 1, 0.001, 2);
  const auto r = computeFeatures(pts, Eigen::Vector3f::Zero(), params());
  EXPECT_GT(median(r, kLinearness), 0.9);
  EXPECT_LT(median(r, kLineVerticality), 0.1);  // a horizontal line
}

TEST(PointFeatures, BlobIsScatter)
{
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 0.1f);
  std::vector<Eigen::Vector3f> blob, plane;
  for (int i = 0; i < 3000; ++i)
    blob.emplace_back(3.0f + n(rng), n(rng), n(rng));
  const auto r = computeFeatures(blob, Eigen::Vector3f::Zero(), params());
  const auto p = computeFeatures(grid({ 1, 1, 0 }, { 0.05f, 0, 0 }, { 0, 0.05f, 0 }, 40, 40, 0.002, 4),
                                 Eigen::Vector3f::Zero(), params());
  EXPECT_GT(median(r, kScatterness), 0.05);
  EXPECT_GT(median(r, kScatterness), 5 * median(p, kScatterness));
  // A perfectly isotropic neighbourhood: the point and the six vertices of an octahedron.
  const std::vector<Eigen::Vector3f> octahedron = { { 0, 0, 0 },  { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 },
                                                    { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
  const auto f = neighbourhoodFeatures(octahedron);
  EXPECT_NEAR(f[kScatterness], 1.0, 1e-5);
  EXPECT_NEAR(f[kLinearness], 0.0, 1e-5);
  EXPECT_NEAR(f[kSurfaceness], 0.0, 1e-5);
}

TEST(PointFeatures, WallAndGroundDifferInOrientation)
{
  const auto ground = grid({ 2, -1, 0 }, { 0.05f, 0, 0 }, { 0, 0.05f, 0 }, 40, 40, 0.002, 5);
  const auto wall = grid({ 5, -1, 0 }, { 0, 0.05f, 0 }, { 0, 0, 0.05f }, 40, 40, 0.002, 6);
  const auto g = computeFeatures(ground, Eigen::Vector3f::Zero(), params());
  const auto w = computeFeatures(wall, Eigen::Vector3f::Zero(), params());
  // Both are planes: the plane-only features alone cannot tell them apart ...
  EXPECT_GT(median(g, kSurfaceness), 0.45);
  EXPECT_GT(median(w, kSurfaceness), 0.45);
  EXPECT_NEAR(median(g, kSurfaceness), median(w, kSurfaceness), 0.05);
  // ... their orientation and height spread can.
  EXPECT_GT(median(g, kNormalVerticality), 0.95);
  EXPECT_LT(median(w, kNormalVerticality), 0.1);
  EXPECT_LT(median(g, kHeightRange), 0.02);
  EXPECT_GT(median(w, kHeightRange), 0.05);
}

// A smooth surface overhead (canopy underside) and the ground differ in height to the sensor.
TEST(PointFeatures, HeightAboveSensorSeparatesOverheadFromGround)
{
  const Eigen::Vector3f centre(0.0f, 0.0f, 0.73f);
  const auto ground = grid({ 1, 1, 0 }, { 0.05f, 0, 0 }, { 0, 0.05f, 0 }, 20, 20, 0.002, 8);
  const auto canopy = grid({ 1, 1, 2.5f }, { 0.05f, 0, 0 }, { 0, 0.05f, 0 }, 20, 20, 0.002, 9);
  const auto g = computeFeatures(ground, centre, params());
  const auto c = computeFeatures(canopy, centre, params());
  EXPECT_NEAR(median(g, kHeightAboveSensor), -0.73, 0.01);
  EXPECT_NEAR(median(c, kHeightAboveSensor), 1.77, 0.01);
  EXPECT_NEAR(median(g, kNormalVerticality), median(c, kNormalVerticality), 0.02);  // alike locally
}

TEST(PointFeatures, OnlyPointsWithinMaxRangeAreClassified)
{
  std::vector<Eigen::Vector3f> pts;
  // A dense line of points along x from 10 m to 14 m, centre at the origin.
  for (int i = 0; i <= 400; ++i)
    pts.emplace_back(10.0f + 0.01f * i, 0.0f, 0.0f);
  const auto r = computeFeatures(pts, Eigen::Vector3f::Zero(), params());
  ASSERT_FALSE(r.index.empty());
  for (int idx : r.index)
    EXPECT_LT(pts[idx].norm(), 12.0f);
  EXPECT_EQ(r.index.size(), 200u);  // 10.00 ... 11.99 m
  // Points just inside the cut-off still find neighbours beyond it.
  EXPECT_TRUE(r.points.back().valid);
  // The cut-off is measured from the scan centre, not from the origin.
  const auto shifted = computeFeatures(pts, Eigen::Vector3f(4.0f, 0.0f, 0.0f), params());
  EXPECT_EQ(shifted.index.size(), pts.size());
}

TEST(PointFeatures, FewerThanFiveNeighboursIsIndefinite)
{
  FeatureParams p = params();
  std::vector<Eigen::Vector3f> pts;
  // Cluster A: 5 points within 0.2 m (each has 4 neighbours) -> indefinite.
  for (int i = 0; i < 5; ++i)
    pts.emplace_back(1.0f + 0.05f * i, 0.0f, 0.0f);
  // Cluster B, 3 m away: 6 points (each has 5 neighbours) -> valid.
  for (int i = 0; i < 6; ++i)
    pts.emplace_back(4.0f, 0.05f * i, 0.01f * (i % 2));
  // Cluster C: 6 points, but spread 0.3 m apart: the far ones lie outside the radius.
  for (int i = 0; i < 6; ++i)
    pts.emplace_back(-4.0f, 0.3f * i, 0.0f);
  const auto r = computeFeatures(pts, Eigen::Vector3f::Zero(), p);
  ASSERT_EQ(r.index.size(), pts.size());
  for (int i = 0; i < 5; ++i)
    EXPECT_FALSE(r.points[i].valid) << "point " << i;
  for (int i = 5; i < 11; ++i)
    EXPECT_TRUE(r.points[i].valid) << "point " << i;
  for (int i = 11; i < 17; ++i)
    EXPECT_FALSE(r.points[i].valid) << "point " << i;  // at most 3 neighbours within 0.5 m
  // With the radius widened to 2 m, cluster C has its five neighbours.
  p.search_radius = 2.0;
  const auto wide = computeFeatures(pts, Eigen::Vector3f::Zero(), p);
  for (int i = 11; i < 17; ++i)
    EXPECT_TRUE(wide.points[i].valid) << "point " << i;
}

TEST(PointFeatures, EmptyAndNonFiniteInput)
{
  const auto empty = computeFeatures(std::vector<Eigen::Vector3f>{}, Eigen::Vector3f::Zero(), params());
  EXPECT_TRUE(empty.index.empty());
  std::vector<Eigen::Vector3f> pts = grid({ 1, 1, 0 }, { 0.05f, 0, 0 }, { 0, 0.05f, 0 }, 5, 5, 0.0, 7);
  pts.emplace_back(NAN, 0.0f, 0.0f);
  pts.emplace_back(1.1f, 1.1f, INFINITY);
  const auto r = computeFeatures(pts, Eigen::Vector3f::Zero(), params());
  EXPECT_EQ(r.index.size(), 25u);
  EXPECT_EQ(r.non_finite, 2);
  // A cloud that claims to be dense is checked all the same (is_dense comes from a message).
  auto cloud = cloudOf(pts);
  cloud->is_dense = true;
  const auto dense = andabata_perception::computeFeatures(cloud, Eigen::Vector3f::Zero(), params());
  EXPECT_EQ(dense.index.size(), 25u);
  for (size_t j = 0; j < dense.index.size(); ++j)
    EXPECT_TRUE(std::isfinite(dense.points[j].feature[kHeightRange]));
  // Only non-finite points: nothing to classify.
  const auto nan_only = computeFeatures({ Eigen::Vector3f(NAN, NAN, NAN) }, Eigen::Vector3f::Zero(), params());
  EXPECT_TRUE(nan_only.index.empty());
  EXPECT_EQ(nan_only.non_finite, 1);
}

TEST(PointFeatures, OnlyTheWantedFeatures)
{
  const auto pts = grid({ 1, 1, 0 }, { 0.05f, 0.01f, 0 }, { 0, 0.05f, 0.02f }, 30, 30, 0.01, 11);
  FeatureParams p = params();
  const auto all = computeFeatures(pts, Eigen::Vector3f(0, 0, 0.7f), p);
  for (const auto only : { kNormalVerticality, kHeightRange, kLinearness, kContextHeightRange })
  {
    p.wanted = 1u << only;
    const auto one = computeFeatures(pts, Eigen::Vector3f(0, 0, 0.7f), p);
    ASSERT_EQ(one.index, all.index);
    for (size_t j = 0; j < all.index.size(); ++j)
    {
      ASSERT_EQ(one.points[j].valid, all.points[j].valid);
      EXPECT_NEAR(one.points[j].feature[only], all.points[j].feature[only], 1e-6) << featureNames()[only];
    }
  }
  EXPECT_GT(median(all, kNormalVerticality), 0.9);
}

// Ground 0.5 m in front of a rock 0.6 m high is locally as level as open ground: only the
// context features tell them apart. A canopy above the scan centre does not count as an obstacle.
TEST(PointFeatures, ContextSeesTheSurroundings)
{
  auto pts = grid({ -6, -6, 0 }, { 0.1f, 0, 0 }, { 0, 0.1f, 0 }, 121, 121, 0.002, 3);
  const auto face = grid({ 2, -0.3f, 0.05f }, { 0, 0.05f, 0 }, { 0, 0, 0.05f }, 13, 11, 0.002, 4);
  const auto top = grid({ 2.05f, -0.3f, 0.6f }, { 0.05f, 0, 0 }, { 0, 0.05f, 0 }, 12, 13, 0.002, 5);
  const auto canopy = grid({ -5, -1, 2.5f }, { 0.1f, 0, 0 }, { 0, 0.1f, 0 }, 21, 21, 0.002, 6);
  for (const auto* part : { &face, &top, &canopy })
    pts.insert(pts.end(), part->begin(), part->end());
  const auto r = computeFeatures(pts, Eigen::Vector3f(0, 0, 0.7f), params());

  const auto& near_rock = pointAt(r, 1.5f, 0, 0);
  EXPECT_NEAR(near_rock.context_height_range, 0.6, 0.02);
  EXPECT_NEAR(near_rock.context_height_above_min, 0.0, 0.02);
  EXPECT_LT(near_rock.height_range, 0.02);  // five neighbours: level ground
  const auto& open = pointAt(r, -2, 3, 0);
  EXPECT_LT(open.context_height_range, 0.02);
  EXPECT_LT(open.context_height_above_min, 0.02);
  const auto& rock_top = pointAt(r, 2.3f, 0, 0.6f);
  EXPECT_NEAR(rock_top.context_height_above_min, 0.6, 0.02);
  EXPECT_NEAR(rock_top.context_height_range, 0.6, 0.02);
  const auto& under_canopy = pointAt(r, -4, 0, 0);
  EXPECT_LT(under_canopy.context_height_range, 0.02);
  const auto& in_canopy = pointAt(r, -4, 0, 2.5f);
  EXPECT_NEAR(in_canopy.context_height_above_min, 2.5, 0.02);
  EXPECT_NEAR(in_canopy.context_height_range, 2.5, 0.02);  // its own height counts
  // 2.5 m from the rock: beyond context_radius (1 m, in cells of 0.25 m).
  EXPECT_LT(pointAt(r, -0.5f, 0, 0).context_height_range, 0.02);
  // Indefinite points get no context either.
  for (const auto& p : r.points)
    if (!p.valid)
      EXPECT_EQ(p.context_height_range, 0.0f);
}

// A 30 degree slope (steeper than the simulator's 20 degree limit) spans more height over the
// context square than a 5 degree one; five neighbours 0.1 m apart see only a few centimetres.
TEST(PointFeatures, ContextSeesTheSlope)
{
  const auto slope = [](float degrees) {
    const float t = std::tan(degrees * float(M_PI) / 180.0f);
    return computeFeatures(grid({ 0, -2, 0 }, { 0.1f, 0, 0.1f * t }, { 0, 0.1f, 0 }, 41, 41, 0.002, 8),
                           Eigen::Vector3f(0, 0, 3.0f), params());
  };
  const auto steep = slope(30.0f), gentle = slope(5.0f);
  // Centre of the patch: the square of +-1.125 m spans 2.25 m of the slope.
  EXPECT_NEAR(pointAt(steep, 2, 0, 2 * std::tan(float(M_PI) / 6)).context_height_range, 2.25 * std::tan(M_PI / 6), 0.1);
  EXPECT_LT(pointAt(gentle, 2, 0, 2 * std::tan(5 * float(M_PI) / 180)).context_height_range, 0.25);
  EXPECT_LT(median(steep, kHeightRange), 0.2);
}
