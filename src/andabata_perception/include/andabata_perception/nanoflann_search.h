#pragma once

// nanoflann behind PCL's search interface, for the PCL versions that lack
// pcl::search::KdTreeNanoflann (PCL < 1.15, e.g. Debian 12's 1.13).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nanoflann.hpp>
#include <pcl/common/point_tests.h>
#include <pcl/search/search.h>

namespace andabata_perception
{

template <typename PointT>
class NanoflannSearch : public pcl::search::Search<PointT>
{
public:
  using Base = pcl::search::Search<PointT>;
  using typename Base::PointCloudConstPtr;
  using Base::nearestKSearch;
  using Base::radiusSearch;
  // setInputCloud returns void up to PCL 1.13 and bool (built or not) later.
  using SetInputResult = decltype(std::declval<Base&>().setInputCloud(std::declval<const PointCloudConstPtr&>()));

  explicit NanoflannSearch(bool sorted = false, int leaf_size = 16)
    : Base("NanoflannSearch", sorted), leaf_size_(leaf_size)
  {
  }
  NanoflannSearch(const NanoflannSearch&) = delete;
  NanoflannSearch& operator=(const NanoflannSearch&) = delete;

  // Builds the tree over the finite points of `cloud` (only those of `indices` when given);
  // results are indices into `cloud`.
  SetInputResult setInputCloud(const PointCloudConstPtr& cloud,
                               const pcl::IndicesConstPtr& indices = pcl::IndicesConstPtr()) override
  {
    this->input_ = cloud;
    this->indices_ = indices;
    tree_.reset();
    points_ = Points();
    mapping_.clear();
    identity_ = true;
    if (cloud)
    {
      auto add = [&](pcl::index_t i) {
        const PointT& p = (*cloud)[i];
        if (!pcl::isXYZFinite(p))
          return;
        points_.xyz.insert(points_.xyz.end(), { p.x, p.y, p.z });
        identity_ = identity_ && i == static_cast<pcl::index_t>(mapping_.size());
        mapping_.push_back(i);
      };
      if (indices)
        std::for_each(indices->begin(), indices->end(), add);
      else
        for (pcl::index_t i = 0; i < static_cast<pcl::index_t>(cloud->size()); ++i)
          add(i);
      if (identity_ && mapping_.size() == cloud->size())
      {
        // Every point indexed: the tree reads the cloud itself, so that the caller's later reads
        // of the neighbours (the covariance) find them in the cache.
        points_.xyz.clear();
        points_.cloud = cloud->points.data();
        points_.n = cloud->size();
      }
      else
      {
        points_.n = mapping_.size();
      }
      if (points_.n > 0)
        tree_.reset(new Tree(3, points_, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size_)));  // builds the index
    }
    return static_cast<SetInputResult>(tree_ != nullptr);
  }

  int nearestKSearch(const PointT& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override
  {
    return search(point, k, std::numeric_limits<float>::max(), k_indices, k_sqr_distances);
  }

  // With max_nn > 0: the max_nn points nearest to `point` within `radius`, nearest first (the
  // k-NN walk seeded with the radius, so that it never leaves the ball).
  int radiusSearch(const PointT& point, double radius, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override
  {
    const float radius_sq = static_cast<float>(radius * radius);
    if (max_nn > 0)
      return search(point, static_cast<int>(max_nn), radius_sq, k_indices, k_sqr_distances);
    k_indices.clear();
    k_sqr_distances.clear();
    if (!tree_)
      return 0;
    const float query[3] = { point.x, point.y, point.z };
    std::vector<std::pair<pcl::index_t, float>> found;
#if NANOFLANN_VERSION < 0x150
    tree_->radiusSearch(query, radius_sq, found, nanoflann::SearchParams(32, 0.0f, this->sorted_results_));
#else
    std::vector<nanoflann::ResultItem<pcl::index_t, float>> items;
    tree_->radiusSearch(query, radius_sq, items, nanoflann::SearchParameters(0.0f, this->sorted_results_));
    for (const auto& item : items)
      found.emplace_back(item.first, item.second);
#endif
    for (const auto& f : found)
    {
      k_indices.push_back(mapping_[f.first]);
      k_sqr_distances.push_back(f.second);
    }
    return static_cast<int>(k_indices.size());
  }

private:
  // The cloud's own points when all are indexed, else packed x, y, z of the indexed finite
  // points (mapping_ gives each one's index in the input cloud).
  struct Points
  {
    const PointT* cloud = nullptr;
    std::vector<float> xyz;
    size_t n = 0;
    size_t kdtree_get_point_count() const { return n; }
    float kdtree_get_pt(size_t i, size_t dim) const
    {
      if (cloud)
        return dim == 0 ? cloud[i].x : dim == 1 ? cloud[i].y : cloud[i].z;
      return xyz[3 * i + dim];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const
    {
      return false;
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Points>, Points, 3, pcl::index_t>;

  int search(const PointT& point, int k, float radius_sq, pcl::Indices& k_indices,
             std::vector<float>& k_sqr_distances) const
  {
    k_indices.clear();
    k_sqr_distances.clear();
    if (!tree_ || k <= 0)
      return 0;
    const float query[3] = { point.x, point.y, point.z };
    k_indices.resize(k);
    k_sqr_distances.resize(k);
    nanoflann::KNNResultSet<float, pcl::index_t> found(k);
    found.init(k_indices.data(), k_sqr_distances.data());
    // Seeding the worst distance prunes the walk to the radius in nanoflann 1.4 (Debian 12);
    // 1.7 (Debian 13) resets it and returns the k nearest at any distance, hence the cut below
    // (results come nearest first).
    k_sqr_distances[k - 1] = radius_sq;
#if NANOFLANN_VERSION < 0x150
    tree_->findNeighbors(found, query, nanoflann::SearchParams());
#else
    tree_->findNeighbors(found, query, nanoflann::SearchParameters());
#endif
    const int n = static_cast<int>(
        std::lower_bound(k_sqr_distances.begin(), k_sqr_distances.begin() + found.size(), radius_sq) -
        k_sqr_distances.begin());
    k_sqr_distances.resize(n);
    k_indices.resize(n);
    if (!identity_)
      for (auto& i : k_indices)
        i = mapping_[i];
    return n;
  }

  int leaf_size_;
  Points points_;
  pcl::Indices mapping_;
  bool identity_ = true;  // mapping_[i] == i: no mapping needed
  std::unique_ptr<Tree> tree_;
};

}  // namespace andabata_perception
