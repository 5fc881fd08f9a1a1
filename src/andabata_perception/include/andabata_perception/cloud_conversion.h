#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <sensor_msgs/PointCloud2.h>

namespace andabata_perception
{

// Points of a cloud with float32 x, y, z and an optional uint32 `label` field.
struct LabelledPoints
{
  std::vector<Eigen::Vector3f> xyz;
  std::vector<uint32_t> label;  // empty when the cloud has no label field
};

// Reads x, y, z (FLOAT32) and `label` (UINT32, optional). Returns false and a message naming
// the problem when the layout is not that (missing field, wrong datatype, truncated data).
bool fromCloud(const sensor_msgs::PointCloud2& cloud, LabelledPoints& out, std::string& error);

// Dense, unorganised cloud (height 1) with x, y, z and, when `label` is not empty, `label`.
void toCloud(const LabelledPoints& points, const std_msgs::Header& header, sensor_msgs::PointCloud2& cloud);

}  // namespace andabata_perception
