#pragma once

#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <sensor_msgs/PointCloud2.h>

#include "andabata_perception/feature_point.h"

namespace andabata_perception
{

// Checks that `cloud` holds x, y, z as single FLOAT32 fields and, when present, `label` as a
// single UINT32, little-endian, with data for width * height points. Returns false and a
// message naming the problem otherwise (missing field, wrong datatype, truncated data).
bool checkLevelledLayout(const sensor_msgs::PointCloud2& cloud, bool& has_label, std::string& error);

// checkLevelledLayout, then pcl::fromROSMsg: x, y, z into `xyz` and, when the cloud has the
// field (has_label), `label` into `labels` (else emptied). The check comes first because
// pcl::fromROSMsg only warns about a missing or mistyped field and leaves its values undefined.
bool fromLevelledCloud(const sensor_msgs::PointCloud2& cloud, pcl::PointCloud<pcl::PointXYZ>& xyz,
                       pcl::PointCloud<pcl::Label>& labels, bool& has_label, std::string& error);

// pcl::toROSMsg of the feature cloud, declaring only x, y, z, the features `feature_ids`
// (Feature values), `label` when `labelled`, and `valid`: the other features' bytes stay in the
// point as padding. The header is `header` as it is (PCL's header keeps microseconds only).
void toFeatureCloud(const pcl::PointCloud<FeaturePoint>& points, const std::vector<int>& feature_ids, bool labelled,
                    const std_msgs::Header& header, sensor_msgs::PointCloud2& cloud);

}  // namespace andabata_perception
