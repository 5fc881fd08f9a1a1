#include "andabata_perception/cloud_conversion.h"

#include <cstring>

#include <sensor_msgs/PointField.h>
#include <sensor_msgs/point_cloud2_iterator.h>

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

bool fromCloud(const sensor_msgs::PointCloud2& cloud, LabelledPoints& out, std::string& error)
{
  out.xyz.clear();
  out.label.clear();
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
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.is_bigendian)
  {
    error = "big-endian clouds are not supported";
    return false;
  }
  if (cloud.row_step < cloud.width * cloud.point_step || cloud.data.size() < static_cast<size_t>(cloud.row_step) * cloud.height)
  {
    error = "data shorter than width * height * point_step";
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
  out.xyz.resize(n);
  if (label)
    out.label.resize(n);
  size_t k = 0;
  for (uint32_t row = 0; row < cloud.height; ++row)
  {
    const uint8_t* base = cloud.data.data() + static_cast<size_t>(row) * cloud.row_step;
    for (uint32_t col = 0; col < cloud.width; ++col, ++k)
    {
      const uint8_t* p = base + static_cast<size_t>(col) * cloud.point_step;
      float v[3];
      for (int i = 0; i < 3; ++i)
        std::memcpy(&v[i], p + xyz[i]->offset, 4);
      out.xyz[k] = Eigen::Vector3f(v[0], v[1], v[2]);
      if (label)
        std::memcpy(&out.label[k], p + label->offset, 4);
    }
  }
  return true;
}

void toCloud(const LabelledPoints& points, const std_msgs::Header& header, sensor_msgs::PointCloud2& cloud)
{
  cloud.header = header;
  const bool labelled = !points.label.empty();
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  if (labelled)
    modifier.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                                  "z", 1, sensor_msgs::PointField::FLOAT32, "label", 1,
                                  sensor_msgs::PointField::UINT32);
  else
    modifier.setPointCloud2Fields(3, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                                  "z", 1, sensor_msgs::PointField::FLOAT32);
  modifier.resize(points.xyz.size());
  cloud.height = 1;
  cloud.width = static_cast<uint32_t>(points.xyz.size());
  cloud.is_dense = true;
  for (size_t i = 0; i < points.xyz.size(); ++i)
  {
    uint8_t* p = cloud.data.data() + i * cloud.point_step;
    std::memcpy(p, points.xyz[i].data(), 12);
    if (labelled)
      std::memcpy(p + 12, &points.label[i], 4);
  }
}

}  // namespace andabata_perception
