#include "andabata_perception/feature_extractor.h"

#include <cstring>

#include <sensor_msgs/PointField.h>

#include "andabata_perception/cloud_conversion.h"

namespace andabata_perception
{

FeatureExtractor::FeatureExtractor(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), tf_buffer_(ros::Duration(30.0)), tf_listener_(tf_buffer_, nh)
{
  pnh.param<std::string>("sensor_frame", sensor_frame_, "laser_link");
  pnh.param("tf_wait", tf_wait_, 1.0);
  pnh.param("neighbours", params_.neighbours, 5);
  pnh.param("search_radius", params_.search_radius, 0.5);
  pnh.param("max_range", params_.max_range, 12.0);
  pnh.param("threads", params_.threads, 0);
  std::vector<std::string> names;
  if (!pnh.getParam("features", names) || names.empty())
  {
    ROS_WARN("feature_extractor: parameter 'features' not set; publishing every candidate feature");
    names.assign(featureNames().begin(), featureNames().end());
  }
  for (const auto& name : names)
  {
    const int id = featureIndex(name);
    if (id < 0)
    {
      ROS_FATAL("feature_extractor: unknown feature '%s' in parameter 'features'", name.c_str());
      throw std::invalid_argument("unknown feature " + name);
    }
    feature_ids_.push_back(id);
  }
  if (params_.neighbours < 1 || params_.search_radius <= 0.0 || params_.max_range <= 0.0)
  {
    ROS_FATAL("feature_extractor: neighbours >= 1, search_radius > 0 and max_range > 0 are required");
    throw std::invalid_argument("bad feature_extractor parameters");
  }
  features_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points/features", 2);
  cloud_sub_ = nh_.subscribe("points/levelled", 2, &FeatureExtractor::cloudCallback, this);
}

void FeatureExtractor::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& cloud)
{
  LabelledPoints in;
  std::string error;
  if (!fromCloud(*cloud, in, error))
  {
    ROS_ERROR_THROTTLE(5.0, "feature_extractor: cloud on points/levelled dropped: %s", error.c_str());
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
    return;
  }

  const FeatureResult result = computeFeatures(in.xyz, centre, params_);
  const bool labelled = !in.label.empty();

  sensor_msgs::PointCloud2::Ptr out(new sensor_msgs::PointCloud2);
  out->header = cloud->header;
  uint32_t offset = 0;
  auto addField = [&](const std::string& name, uint8_t type, uint32_t size) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    out->fields.push_back(f);
    offset += size;
  };
  for (const char* axis : { "x", "y", "z" })
    addField(axis, sensor_msgs::PointField::FLOAT32, 4);
  for (int id : feature_ids_)
    addField(featureNames()[id], sensor_msgs::PointField::FLOAT32, 4);
  const uint32_t label_offset = offset;
  if (labelled)
    addField("label", sensor_msgs::PointField::UINT32, 4);
  const uint32_t valid_offset = offset;
  addField("valid", sensor_msgs::PointField::UINT8, 1);
  out->point_step = (offset + 3) / 4 * 4;
  out->height = 1;
  out->width = static_cast<uint32_t>(result.index.size());
  out->row_step = out->point_step * out->width;
  out->is_bigendian = false;
  out->is_dense = true;
  out->data.assign(static_cast<size_t>(out->row_step), 0);
  for (size_t j = 0; j < result.index.size(); ++j)
  {
    uint8_t* p = out->data.data() + j * out->point_step;
    std::memcpy(p, in.xyz[result.index[j]].data(), 12);
    for (size_t f = 0; f < feature_ids_.size(); ++f)
      std::memcpy(p + 12 + 4 * f, &result.features[j][feature_ids_[f]], 4);
    if (labelled)
      std::memcpy(p + label_offset, &in.label[result.index[j]], 4);
    p[valid_offset] = result.valid[j];
  }
  features_pub_.publish(out);
}

}  // namespace andabata_perception
