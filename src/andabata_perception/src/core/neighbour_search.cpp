#include "andabata_perception/neighbour_search.h"

#include <algorithm>
#include <stdexcept>

#include <pcl/search/kdtree.h>
#include <pcl/search/octree.h>
#if __has_include(<pcl/search/kdtree_nanoflann.h>)
#include <pcl/search/kdtree_nanoflann.h>  // PCL >= 1.15; usable only when PCL was built with nanoflann
#endif
#if defined(PCL_HAS_NANOFLANN) && PCL_HAS_NANOFLANN
#define ANDABATA_PCL_KDTREE_NANOFLANN 1
#else
#include "andabata_perception/nanoflann_search.h"
#define ANDABATA_PCL_KDTREE_NANOFLANN 0
#endif

namespace andabata_perception
{

const std::vector<std::string>& searchBackendNames()
{
  static const std::vector<std::string> names = { "kdtree", "octree", "nanoflann" };
  return names;
}

const std::string& searchBackendName(SearchBackend backend)
{
  return searchBackendNames().at(static_cast<size_t>(backend));
}

bool parseSearchBackend(const std::string& name, SearchBackend& backend)
{
  const auto& names = searchBackendNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end())
    return false;
  backend = static_cast<SearchBackend>(it - names.begin());
  return true;
}

bool pclHasKdTreeNanoflann()
{
  return ANDABATA_PCL_KDTREE_NANOFLANN;
}

namespace
{
// Points per leaf of the nanoflann kd-tree: 16 took ~3 % less time than 10 on the fixture.
constexpr int kLeafSize = 16;
}  // namespace

// Backends whose radiusSearch(max_nn) gives the max_nn nearest within the radius. Not the octree
// (the first found), nor PCL's own KdTreeNanoflann (where PCL has it: not Debian 12's or 13's),
// which is not known to; for those the k-NN search followed by the radius cut gives the same set.
NeighbourSearch::NeighbourSearch(SearchBackend backend, double octree_resolution)
  : radius_search_gives_nearest_(backend == SearchBackend::kKdTree ||
                                 (backend == SearchBackend::kNanoflann && !ANDABATA_PCL_KDTREE_NANOFLANN))
{
  switch (backend)
  {
    case SearchBackend::kKdTree:
      search_.reset(new pcl::search::KdTree<pcl::PointXYZ>(false));
      break;
    case SearchBackend::kOctree:
      if (!(octree_resolution > 0.0))
        throw std::invalid_argument("octree_resolution must be > 0");
      search_.reset(new pcl::search::Octree<pcl::PointXYZ>(octree_resolution));
      break;
    case SearchBackend::kNanoflann:
#if ANDABATA_PCL_KDTREE_NANOFLANN
      search_.reset(new pcl::search::KdTreeNanoflann<pcl::PointXYZ>(false, kLeafSize));
#else
      search_.reset(new NanoflannSearch<pcl::PointXYZ>(false, kLeafSize));
#endif
      break;
  }
  if (!search_)
    throw std::invalid_argument("unknown search backend");
}

void NeighbourSearch::setInputCloud(const Cloud::ConstPtr& cloud, const pcl::IndicesConstPtr& indices)
{
  search_->setInputCloud(cloud, indices);
}

int NeighbourSearch::nearestWithin(const pcl::PointXYZ& point, int k, double radius, pcl::Indices& indices,
                                   std::vector<float>& sqr_distances) const
{
  if (radius_search_gives_nearest_)
    return search_->radiusSearch(point, radius, indices, sqr_distances, static_cast<unsigned int>(k));
  const int found = search_->nearestKSearch(point, k, indices, sqr_distances);
  const float radius_sq = static_cast<float>(radius * radius);
  int kept = 0;
  for (int i = 0; i < found; ++i)
  {
    if (sqr_distances[i] < radius_sq)
    {
      indices[kept] = indices[i];
      sqr_distances[kept] = sqr_distances[i];
      ++kept;
    }
  }
  indices.resize(kept);
  sqr_distances.resize(kept);
  return kept;
}

}  // namespace andabata_perception
