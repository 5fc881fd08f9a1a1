#include "andabata_perception/cloud_conversion.h"

#include <algorithm>

#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/PointField.h>

#include "andabata_perception/point_features.h"

namespace andabata_perception
{

namespace
{
const sensor_msgs::PointField* findField(const sensor_msgs::PointCloud2& cloud, const std::string& name)
{
  for (const auto& f : cloud.fields)
    if (f.name == name)
      return &f;
  return nullptr;
}
}  // namespace

bool checkLevelledLayout(const sensor_msgs::PointCloud2& cloud, bool& has_label, std::string& error)
{
  has_label = false;
  const sensor_msgs::PointField* xyz[3] = { findField(cloud, "x"), findField(cloud, "y"), findField(cloud, "z") };
  for (int i = 0; i < 3; ++i)
  {
    if (!xyz[i] || xyz[i]->datatype != sensor_msgs::PointField::FLOAT32 || xyz[i]->count != 1)
    {
      error = std::string("field '") + "xyz"[i] + "' missing or not a single FLOAT32";
      return false;
    }
  }
  const sensor_msgs::PointField* label = findField(cloud, "label");
  if (label && (label->datatype != sensor_msgs::PointField::UINT32 || label->count != 1))
  {
    error = "field 'label' is not a single UINT32";
    return false;
  }
  if (cloud.is_bigendian)
  {
    error = "big-endian clouds are not supported";
    return false;
  }
  if (static_cast<size_t>(cloud.row_step) < static_cast<size_t>(cloud.width) * cloud.point_step ||
      cloud.data.size() < static_cast<size_t>(cloud.row_step) * cloud.height)
  {
    error = "data (" + std::to_string(cloud.data.size()) + " bytes) shorter than " + std::to_string(cloud.height) +
            " rows of " + std::to_string(cloud.width) + " points of " + std::to_string(cloud.point_step) + " bytes";
    return false;
  }
  for (const auto* f : { xyz[0], xyz[1], xyz[2], label })
  {
    if (f && f->offset + 4 > cloud.point_step)
    {
      error = "field '" + f->name + "' lies beyond point_step";
      return false;
    }
  }
  has_label = label != nullptr;
  return true;
}

bool fromLevelledCloud(const sensor_msgs::PointCloud2& cloud, pcl::PointCloud<pcl::PointXYZ>& xyz,
                       pcl::PointCloud<pcl::Label>& labels, bool& has_label, std::string& error)
{
  xyz.clear();
  labels.clear();
  if (!checkLevelledLayout(cloud, has_label, error))
    return false;
  pcl::fromROSMsg(cloud, xyz);
  if (has_label)
    pcl::fromROSMsg(cloud, labels);
  return true;
}

void toFeatureCloud(const pcl::PointCloud<FeaturePoint>& points, const std::vector<int>& feature_ids, bool labelled,
                    const std_msgs::Header& header, sensor_msgs::PointCloud2& cloud)
{
  pcl::toROSMsg(points, cloud);
  std::vector<std::string> declared = { "x", "y", "z", "valid" };
  for (const int id : feature_ids)
    declared.push_back(featureNames().at(id));
  if (labelled)
    declared.push_back("label");
  auto& fields = cloud.fields;
  fields.erase(std::remove_if(fields.begin(), fields.end(),
                              [&](const sensor_msgs::PointField& f) {
                                return std::find(declared.begin(), declared.end(), f.name) == declared.end();
                              }),
               fields.end());
  cloud.header = header;
}

}  // namespace andabata_perception
