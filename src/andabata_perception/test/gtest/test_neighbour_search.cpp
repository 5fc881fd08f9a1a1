#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/search/brute_force.h>

#include "andabata_perception/nanoflann_search.h"
#include "andabata_perception/neighbour_search.h"

using namespace andabata_perception;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace
{
const std::vector<SearchBackend> kBackends = { SearchBackend::kKdTree, SearchBackend::kOctree, SearchBackend::kNanoflann };

// A deterministic stand-in for a scan: noisy ground whose density falls with the distance to
// the origin, a wall, a few isolated points, exact duplicates and non-finite points.
Cloud::Ptr scene()
{
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> angle(0.0f, 2.0f * float(M_PI));
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  Cloud::Ptr cloud(new Cloud);
  for (int i = 0; i < 3000; ++i)
  {
    const float r = 0.5f + 8.0f * unit(rng) * unit(rng);  // denser near the origin
    const float a = angle(rng);
    cloud->push_back(pcl::PointXYZ(r * std::cos(a), r * std::sin(a), noise(rng)));
  }
  for (int i = 0; i < 600; ++i)
    cloud->push_back(pcl::PointXYZ(4.0f + noise(rng), -1.5f + 3.0f * unit(rng), 1.5f * unit(rng)));
  for (int i = 0; i < 20; ++i)
    cloud->push_back(pcl::PointXYZ(-15.0f - 1.3f * i, 3.0f, 0.0f));  // 1.3 m apart: no neighbours within 0.5 m
  for (int i = 0; i < 30; ++i)
    cloud->push_back((*cloud)[i * 50]);  // exact duplicates
  cloud->push_back(pcl::PointXYZ(NAN, 0.0f, 0.0f));
  cloud->push_back(pcl::PointXYZ(1.0f, INFINITY, 0.0f));
  cloud->push_back(pcl::PointXYZ(1.0f, 1.0f, -INFINITY));
  cloud->is_dense = false;
  return cloud;
}

pcl::IndicesPtr finiteIndices(const Cloud& cloud)
{
  pcl::IndicesPtr indices(new pcl::Indices);
  for (size_t i = 0; i < cloud.size(); ++i)
    if (pcl::isXYZFinite(cloud[i]))
      indices->push_back(static_cast<pcl::index_t>(i));
  return indices;
}

// The k nearest within the radius by brute force (PCL's own BruteForce search), sorted by index.
pcl::Indices bruteForce(const pcl::search::BruteForce<pcl::PointXYZ>& brute, const pcl::PointXYZ& p, int k,
                        double radius, std::vector<float>* sqr = nullptr)
{
  pcl::Indices idx;
  std::vector<float> d;
  brute.nearestKSearch(p, k, idx, d);
  pcl::Indices kept;
  std::vector<float> kept_d;
  for (size_t i = 0; i < idx.size(); ++i)
    if (d[i] < radius * radius)
    {
      kept.push_back(idx[i]);
      kept_d.push_back(d[i]);
    }
  std::sort(kept.begin(), kept.end());
  std::sort(kept_d.begin(), kept_d.end());
  if (sqr)
    *sqr = kept_d;
  return kept;
}
}  // namespace

TEST(NeighbourSearch, BackendNames)
{
  for (const auto b : kBackends)
  {
    SearchBackend parsed;
    ASSERT_TRUE(parseSearchBackend(searchBackendName(b), parsed));
    EXPECT_EQ(parsed, b);
  }
  EXPECT_EQ(searchBackendNames(), (std::vector<std::string>{ "kdtree", "octree", "nanoflann" }));
  SearchBackend unused;
  EXPECT_FALSE(parseSearchBackend("flann", unused));
  EXPECT_FALSE(parseSearchBackend("", unused));
  EXPECT_FALSE(parseSearchBackend("KdTree", unused));
  EXPECT_THROW(NeighbourSearch(SearchBackend::kOctree, 0.0), std::invalid_argument);
}

// Every backend returns the same k nearest points within the radius as a brute-force search,
// never a non-finite point, never one beyond the radius.
TEST(NeighbourSearch, EveryBackendFindsTheBruteForceNeighbours)
{
  const auto cloud = scene();
  const auto finite = finiteIndices(*cloud);
  pcl::search::BruteForce<pcl::PointXYZ> brute;
  brute.setInputCloud(cloud, finite);
  const int k = 6;
  const double radius = 0.5;
  for (const auto backend : kBackends)
  {
    NeighbourSearch search(backend, 0.1);
    search.setInputCloud(cloud, finite);
    int with_full_hood = 0, only_itself = 0;
    for (const auto q : *finite)
    {
      pcl::Indices found;
      std::vector<float> sqr;
      const int n = search.nearestWithin((*cloud)[q], k, radius, found, sqr);
      ASSERT_EQ(n, static_cast<int>(found.size()));
      ASSERT_EQ(found.size(), sqr.size());
      for (size_t i = 0; i < found.size(); ++i)
      {
        ASSERT_TRUE(pcl::isXYZFinite((*cloud)[found[i]])) << searchBackendName(backend);
        ASSERT_LT(sqr[i], radius * radius);
      }
      std::sort(found.begin(), found.end());
      std::vector<float> expected_sqr;
      const auto expected = bruteForce(brute, (*cloud)[q], k, radius, &expected_sqr);
      if (found != expected)
      {
        // Only a tie at the k-th distance may pick another point at the same distance.
        std::sort(sqr.begin(), sqr.end());
        ASSERT_EQ(sqr.size(), expected_sqr.size()) << searchBackendName(backend) << " point " << q;
        for (size_t i = 0; i < sqr.size(); ++i)
          ASSERT_FLOAT_EQ(sqr[i], expected_sqr[i]) << searchBackendName(backend) << " point " << q;
      }
      with_full_hood += n == k;
      only_itself += n == 1;  // the query point is in the index
    }
    // The scene has both crowded and isolated points.
    EXPECT_GT(with_full_hood, 3000) << searchBackendName(backend);
    EXPECT_GE(only_itself, 20) << searchBackendName(backend);
  }
}

TEST(NeighbourSearch, ResultsIndexTheInputCloudWhenBuiltOnASubset)
{
  const auto cloud = scene();
  // Only the wall (indices 3000..3599) is indexed: every neighbour found lies on it.
  pcl::IndicesPtr wall(new pcl::Indices);
  for (int i = 3000; i < 3600; ++i)
    wall->push_back(i);
  for (const auto backend : kBackends)
  {
    NeighbourSearch search(backend, 0.1);
    search.setInputCloud(cloud, wall);
    pcl::Indices found;
    std::vector<float> sqr;
    EXPECT_EQ(search.nearestWithin(pcl::PointXYZ(4.0f, 0.0f, 0.5f), 6, 0.5, found, sqr), 6);
    for (const auto i : found)
    {
      EXPECT_GE(i, 3000) << searchBackendName(backend);
      EXPECT_LT(i, 3600) << searchBackendName(backend);
    }
    // The ground near the origin is not indexed.
    EXPECT_EQ(search.nearestWithin(pcl::PointXYZ(1.0f, 0.0f, 0.0f), 6, 0.5, found, sqr), 0)
        << searchBackendName(backend);
  }
}

// The package's own nanoflann adaptor, tested on its own: on PCL >= 1.15 the nanoflann backend
// may be PCL's KdTreeNanoflann instead.
TEST(NanoflannSearch, MatchesBruteForce)
{
  const auto cloud = scene();
  NanoflannSearch<pcl::PointXYZ> search(true);
  search.setInputCloud(cloud);  // no indices: skips the non-finite points itself
  pcl::search::BruteForce<pcl::PointXYZ> brute;
  brute.setInputCloud(cloud, finiteIndices(*cloud));
  for (size_t q = 0; q < cloud->size(); q += 7)
  {
    const auto& p = (*cloud)[q];
    if (!pcl::isXYZFinite(p))
      continue;
    // k nearest, unbounded: as brute force, nearest first.
    pcl::Indices idx, brute_idx;
    std::vector<float> d, brute_d;
    ASSERT_EQ(search.nearestKSearch(p, 4, idx, d), 4);
    brute.nearestKSearch(p, 4, brute_idx, brute_d);
    std::sort(brute_d.begin(), brute_d.end());
    ASSERT_TRUE(std::is_sorted(d.begin(), d.end()));
    for (int i = 0; i < 4; ++i)
      ASSERT_FLOAT_EQ(d[i], brute_d[i]);
    // Everything within 0.3 m, sorted (sorted_results_ = true).
    search.radiusSearch(p, 0.3, idx, d);
    brute.radiusSearch(p, 0.3, brute_idx, brute_d);
    std::sort(brute_d.begin(), brute_d.end());
    ASSERT_TRUE(std::is_sorted(d.begin(), d.end()));
    std::sort(idx.begin(), idx.end());
    std::sort(brute_idx.begin(), brute_idx.end());
    ASSERT_EQ(idx, brute_idx) << "point " << q;
    // At most 3 within 0.3 m: the 3 nearest.
    search.radiusSearch(p, 0.3, idx, d, 3);
    ASSERT_EQ(idx.size(), std::min<size_t>(3, brute_idx.size()));
    for (size_t i = 0; i < idx.size(); ++i)
      ASSERT_FLOAT_EQ(d[i], brute_d[i]);
  }
  // An empty cloud builds nothing and finds nothing.
  NanoflannSearch<pcl::PointXYZ> empty;
  empty.setInputCloud(Cloud::Ptr(new Cloud));
  pcl::Indices idx;
  std::vector<float> d;
  EXPECT_EQ(empty.nearestKSearch(pcl::PointXYZ(0, 0, 0), 3, idx, d), 0);
  EXPECT_EQ(empty.radiusSearch(pcl::PointXYZ(0, 0, 0), 1.0, idx, d), 0);
}
