#pragma once

// The neighbourhood query of the features, "the k nearest points within a radius", through
// PCL's pcl::search::Search interface, with the backend chosen by name.
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

namespace andabata_perception
{

enum class SearchBackend
{
  kKdTree,     // pcl::search::KdTree (FLANN)
  kOctree,     // pcl::search::Octree
  kNanoflann,  // pcl::search::KdTreeNanoflann where PCL has it (>= 1.15), else NanoflannSearch
};

// Names as in the search_backend parameter, in SearchBackend order.
const std::vector<std::string>& searchBackendNames();
const std::string& searchBackendName(SearchBackend backend);
// False for an unknown name.
bool parseSearchBackend(const std::string& name, SearchBackend& backend);
// True when the nanoflann backend is PCL's own pcl::search::KdTreeNanoflann (decided at build time).
bool pclHasKdTreeNanoflann();

class NeighbourSearch
{
public:
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;

  // octree_resolution: side of the octree's leaf voxels (m), used by kOctree only.
  NeighbourSearch(SearchBackend backend, double octree_resolution);

  // Builds the index over the points of `indices` (all finite); results index into `cloud`.
  void setInputCloud(const Cloud::ConstPtr& cloud, const pcl::IndicesConstPtr& indices);

  // Up to k points nearest to `point` at a squared distance below radius^2, in any order.
  // Safe to call from several threads at once.
  int nearestWithin(const pcl::PointXYZ& point, int k, double radius, pcl::Indices& indices,
                    std::vector<float>& sqr_distances) const;

  const pcl::search::Search<pcl::PointXYZ>& search() const { return *search_; }

private:
  pcl::search::Search<pcl::PointXYZ>::Ptr search_;
  // The kd-trees' radiusSearch with max_nn returns the max_nn nearest points within the radius;
  // PCL's octree returns the first max_nn it meets, so it is asked for the k nearest instead.
  bool radius_search_gives_nearest_;
};

}  // namespace andabata_perception
