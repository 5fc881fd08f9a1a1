#include "andabata_perception/feature_extractor.h"

#include <stdexcept>

#include "andabata_perception/cloud_conversion.h"
#include "andabata_perception/node_parameters.h"

namespace andabata_perception
{

namespace
{
const char* const kNode = "feature_extractor";

std::string joined(const std::vector<std::string>& names)
{
  std::string out;
  for (const auto& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

FeatureExtractor::FeatureExtractor(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), tf_buffer_(ros::Duration(30.0)), tf_listener_(tf_buffer_, nh), diagnostics_(nh, pnh, pnh.getNamespace())
{
  sensor_frame_ = requiredParam<std::string>(pnh, kNode, "sensor_frame");
  tf_wait_ = requiredParam<double>(pnh, kNode, "tf_wait");
  max_points_ = requiredParam<int>(pnh, kNode, "max_points");
  params_.neighbours = requiredParam<int>(pnh, kNode, "neighbours");
  params_.search_radius = requiredParam<double>(pnh, kNode, "search_radius");
  params_.max_range = requiredParam<double>(pnh, kNode, "max_range");
  params_.threads = requiredParam<int>(pnh, kNode, "threads");
  const auto backend = requiredParam<std::string>(pnh, kNode, "search_backend");
  if (!parseSearchBackend(backend, params_.search_backend))
    throw ParameterError("feature_extractor: unknown search_backend '" + backend + "' (one of: " +
                         joined(searchBackendNames()) + ")");
  params_.octree_resolution = requiredParam<double>(pnh, kNode, "octree_resolution");
  params_.context_radius = requiredParam<double>(pnh, kNode, "context_radius");
  params_.context_cell = requiredParam<double>(pnh, kNode, "context_cell");
  const auto names = requiredParam<std::vector<std::string>>(pnh, kNode, "features");
  for (const auto& name : names)
  {
    const int id = featureIndex(name);
    if (id < 0)
      throw ParameterError("feature_extractor: unknown feature '" + name + "' in parameter 'features'");
    feature_ids_.push_back(id);
  }
  params_.wanted = 0;
  for (const int id : feature_ids_)
    params_.wanted |= 1u << id;
  if (feature_ids_.empty() || params_.neighbours < 1 || params_.search_radius <= 0.0 || params_.max_range <= 0.0 ||
      params_.threads < 0 || params_.octree_resolution <= 0.0 || params_.context_cell <= 0.0 ||
      params_.context_radius < params_.context_cell || tf_wait_ <= 0.0 || max_points_ < 1)
    throw ParameterError("feature_extractor: features not empty, neighbours >= 1, search_radius > 0, "
                         "max_range > 0, threads >= 0, octree_resolution > 0, context_cell > 0, context_radius >= "
                         "context_cell, tf_wait > 0 and max_points >= 1 are required (config/perception.yaml)");
  ROS_INFO("feature_extractor: %d nearest neighbours within %.2f m, search backend %s (%s), %d threads",
           params_.neighbours, params_.search_radius, backend.c_str(),
           NeighbourSearch(params_.search_backend, params_.octree_resolution).search().getName().c_str(),
           params_.threads);
  const auto rate = requiredParam<std::vector<double>>(pnh, kNode, "diagnostics/rate");
  const int window = requiredParam<int>(pnh, kNode, "diagnostics/window");
  if (rate.size() != 2 || !(rate[0] > 0.0 && rate[0] <= rate[1]) || window < 1)
    throw ParameterError("feature_extractor: diagnostics/rate must be [min, max] Hz with 0 < min <= max and "
                         "diagnostics/window >= 1 (config/perception.yaml)");
  rate_[0] = rate[0];
  rate_[1] = rate[1];
  out_freq_.reset(new diagnostic_updater::HeaderlessTopicDiagnostic(
      "points/features", diagnostics_, diagnostic_updater::FrequencyStatusParam(&rate_[0], &rate_[1], 0.1, window)));
  diagnostics_.add("features", this, &FeatureExtractor::diagnose);
  // update() publishes every ~diagnostic_period (1 s)
  diagnostics_timer_ = nh_.createTimer(ros::Duration(0.25), [this](const ros::TimerEvent&) { diagnostics_.update(); });

  features_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points/features", 2);
  cloud_sub_ = nh_.subscribe("points/levelled", 2, &FeatureExtractor::cloudCallback, this);
}

void FeatureExtractor::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& cloud)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Label> labels;
  bool labelled = false;
  std::string error;
  const std::size_t points = static_cast<std::size_t>(cloud->width) * cloud->height;
  if (points > static_cast<std::size_t>(max_points_))
    error = std::to_string(points) + " points, more than max_points " + std::to_string(max_points_);
  if (!error.empty() || !fromLevelledCloud(*cloud, *xyz, labels, labelled, error))
  {
    ROS_ERROR_THROTTLE(5.0, "feature_extractor: cloud on points/levelled dropped: %s", error.c_str());
    dropped(error);
    return;
  }
  Eigen::Vector3f centre;
  try
  {
    const auto t = tf_buffer_.lookupTransform(cloud->header.frame_id, sensor_frame_, cloud->header.stamp,
                                              ros::Duration(tf_wait_));
    centre = Eigen::Vector3f(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
  }
  catch (const tf2::TransformException& e)
  {
    ROS_WARN_THROTTLE(5.0, "feature_extractor: no scan centre (TF %s -> %s at %.3f): cloud dropped: %s",
                      cloud->header.frame_id.c_str(), sensor_frame_.c_str(), cloud->header.stamp.toSec(), e.what());
    dropped(std::string("no scan centre: ") + e.what());
    return;
  }

  FeatureResult result = computeFeatures(xyz, centre, params_);
  // An empty or partly non-finite cloud still gets its (smaller) feature cloud: downstream
  // nodes, and a synchronous simulator waiting for the map, see that the scan was processed.
  if (xyz->empty())
    ROS_WARN_THROTTLE(5.0, "feature_extractor: cloud on points/levelled has no points: empty feature cloud");
  else if (result.non_finite > 0)
    ROS_WARN_THROTTLE(5.0, "feature_extractor: %d of %zu points on points/levelled have non-finite coordinates: "
                           "left out of points/features",
                      result.non_finite, xyz->size());
  if (labelled)
    for (size_t j = 0; j < result.index.size(); ++j)
      result.points[j].label = labels[result.index[j]].label;

  sensor_msgs::PointCloud2::Ptr out(new sensor_msgs::PointCloud2);
  toFeatureCloud(result.points, feature_ids_, labelled, cloud->header, *out);
  features_pub_.publish(out);
  out_freq_->tick();
}

void FeatureExtractor::dropped(const std::string& why)
{
  std::lock_guard<std::mutex> lock(diagnostics_mutex_);
  ++dropped_;
  last_error_ = why;
}

void FeatureExtractor::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(diagnostics_mutex_);
  if (dropped_ > dropped_reported_)
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%d clouds dropped, last: %s", dropped_ - dropped_reported_,
                  last_error_.c_str());
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
  dropped_reported_ = dropped_;
  stat.add("dropped clouds", dropped_);
  stat.add("last error", last_error_);
}

}  // namespace andabata_perception
