// The message side of the feature extractor: sensor_msgs/PointCloud2 <-> pcl::PointCloud
// through pcl_conversions, the published layout, and the bad layouts that must be refused.
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include "andabata_perception/cloud_conversion.h"
#include "andabata_perception/point_features.h"

using namespace andabata_perception;
using sensor_msgs::PointField;

namespace
{
pcl::PointCloud<FeaturePoint> randomFeatureCloud(int n)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  pcl::PointCloud<FeaturePoint> cloud;
  for (int i = 0; i < n; ++i)
  {
    FeaturePoint p{};
    p.x = u(rng);
    p.y = u(rng);
    p.z = u(rng);
    for (float& f : p.feature)
      f = u(rng);
    p.label = static_cast<uint32_t>(i % 4);
    p.valid = static_cast<uint8_t>(i % 2);
    cloud.push_back(p);
  }
  return cloud;
}

std_msgs::Header header()
{
  std_msgs::Header h;
  h.frame_id = "odom";
  h.stamp = ros::Time(1234, 567890123);  // nanoseconds that PCL's microsecond stamp would lose
  return h;
}

// x, y, z [, label] cloud of n points as the scan assembler writes it.
sensor_msgs::PointCloud2 levelled(int n, bool labelled)
{
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header();
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  if (labelled)
    modifier.setPointCloud2Fields(4, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                                  PointField::FLOAT32, "label", 1, PointField::UINT32);
  else
    modifier.setPointCloud2Fields(3, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                                  PointField::FLOAT32);
  modifier.resize(n);
  for (int i = 0; i < n; ++i)
  {
    uint8_t* p = cloud.data.data() + i * cloud.point_step;
    const float xyz[3] = { 0.5f * i, -0.25f * i, 0.125f * i };
    std::memcpy(p, xyz, 12);
    if (labelled)
    {
      const uint32_t label = 3 - i % 4;
      std::memcpy(p + 12, &label, 4);
    }
  }
  return cloud;
}

std::vector<std::string> fieldNames(const sensor_msgs::PointCloud2& cloud)
{
  std::vector<std::string> names;
  for (const auto& f : cloud.fields)
    names.push_back(f.name);
  return names;
}

}  // namespace

// The registered point type survives pcl::toROSMsg -> pcl::fromROSMsg with every field.
TEST(CloudConversion, FeaturePointRoundTrip)
{
  const auto in = randomFeatureCloud(257);
  sensor_msgs::PointCloud2 msg;
  pcl::toROSMsg(in, msg);
  EXPECT_EQ(msg.width * msg.height, 257u);
  EXPECT_EQ(msg.point_step, sizeof(FeaturePoint));
  std::vector<std::string> expected = { "x", "y", "z" };
  expected.insert(expected.end(), featureNames().begin(), featureNames().end());
  expected.push_back("label");
  expected.push_back("valid");
  EXPECT_EQ(fieldNames(msg), expected);
  for (const auto& f : msg.fields)
  {
    const uint8_t type = f.name == "label" ? PointField::UINT32 : f.name == "valid" ? PointField::UINT8 : PointField::FLOAT32;
    EXPECT_EQ(f.datatype, type) << f.name;
    EXPECT_EQ(f.count, 1u) << f.name;
  }
  pcl::PointCloud<FeaturePoint> out;
  pcl::fromROSMsg(msg, out);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i)
  {
    EXPECT_EQ(out[i].x, in[i].x);
    EXPECT_EQ(out[i].y, in[i].y);
    EXPECT_EQ(out[i].z, in[i].z);
    for (int k = 0; k < kNumFeatures; ++k)
      EXPECT_EQ(out[i].feature[k], in[i].feature[k]) << featureNames()[k];
    EXPECT_EQ(out[i].label, in[i].label);
    EXPECT_EQ(out[i].valid, in[i].valid);
  }
  // The named members and the indexed array are the same memory.
  EXPECT_EQ(&in[0].feature[kHeightRange], &in[0].height_range);
  EXPECT_EQ(&in[0].feature[kHeightAboveSensor], &in[0].height_above_sensor);
}

// The published cloud declares the configured features, valid and (when labelled) label;
// values read back by name; the stamp keeps its nanoseconds.
TEST(CloudConversion, PublishedFeatureCloud)
{
  const auto in = randomFeatureCloud(33);
  const std::vector<int> chosen = { kNormalVerticality, kHeightRange, kHeightAboveSensor };
  for (const bool labelled : { false, true })
  {
    sensor_msgs::PointCloud2 msg;
    toFeatureCloud(in, chosen, labelled, header(), msg);
    EXPECT_EQ(msg.header.stamp, header().stamp);
    EXPECT_EQ(msg.header.frame_id, "odom");
    std::vector<std::string> expected = { "x", "y", "z", "normal_verticality", "height_range", "height_above_sensor" };
    if (labelled)
      expected.push_back("label");
    expected.push_back("valid");
    EXPECT_EQ(fieldNames(msg), expected);
    ASSERT_EQ(msg.width, 33u);
    EXPECT_EQ(msg.height, 1u);
    EXPECT_FALSE(msg.is_bigendian);
    EXPECT_GE(msg.data.size(), static_cast<size_t>(msg.row_step));
    sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), hr(msg, "height_range"), hs(msg, "height_above_sensor");
    sensor_msgs::PointCloud2ConstIterator<uint8_t> valid(msg, "valid");
    for (size_t i = 0; i < in.size(); ++i, ++x, ++hr, ++hs, ++valid)
    {
      EXPECT_EQ(*x, in[i].x);
      EXPECT_EQ(*hr, in[i].height_range);
      EXPECT_EQ(*hs, in[i].height_above_sensor);
      EXPECT_EQ(*valid, in[i].valid);
    }
    if (labelled)
    {
      sensor_msgs::PointCloud2ConstIterator<uint32_t> label(msg, "label");
      for (size_t i = 0; i < in.size(); ++i, ++label)
        EXPECT_EQ(*label, in[i].label);
    }
  }
  // An empty cloud still declares its fields.
  sensor_msgs::PointCloud2 empty;
  toFeatureCloud(pcl::PointCloud<FeaturePoint>(), chosen, false, header(), empty);
  EXPECT_EQ(empty.width * empty.height, 0u);
  EXPECT_EQ(empty.fields.size(), 7u);
}

TEST(CloudConversion, LevelledCloudToPcl)
{
  for (const bool labelled : { false, true })
  {
    const auto msg = levelled(20, labelled);
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::PointCloud<pcl::Label> labels;
    bool has_label = !labelled;
    std::string error;
    ASSERT_TRUE(fromLevelledCloud(msg, xyz, labels, has_label, error)) << error;
    EXPECT_EQ(has_label, labelled);
    ASSERT_EQ(xyz.size(), 20u);
    EXPECT_EQ(labels.size(), labelled ? 20u : 0u);
    for (int i = 0; i < 20; ++i)
    {
      EXPECT_EQ(xyz[i].x, 0.5f * i);
      EXPECT_EQ(xyz[i].y, -0.25f * i);
      EXPECT_EQ(xyz[i].z, 0.125f * i);
      if (labelled)
      {
        EXPECT_EQ(labels[i].label, static_cast<uint32_t>(3 - i % 4));
      }
    }
  }
  // Zero points is a valid (empty) cloud.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::PointCloud<pcl::Label> labels;
  bool has_label;
  std::string error;
  EXPECT_TRUE(fromLevelledCloud(levelled(0, true), xyz, labels, has_label, error)) << error;
  EXPECT_TRUE(xyz.empty());
  EXPECT_TRUE(has_label);
}

// Every layout the feature extractor cannot read is refused with a message naming the problem.
TEST(CloudConversion, BadLayoutsAreRefused)
{
  struct Case
  {
    std::string what;
    sensor_msgs::PointCloud2 cloud;
    std::string message;  // part of the error
  };
  std::vector<Case> cases;
  auto add = [&](const std::string& what, const std::string& message, auto change) {
    Case c{ what, levelled(10, true), message };
    change(c.cloud);
    cases.push_back(c);
  };
  add("no z", "field 'z' missing", [](sensor_msgs::PointCloud2& c) { c.fields.erase(c.fields.begin() + 2); });
  add("x as FLOAT64", "field 'x' missing or not a single FLOAT32",
      [](sensor_msgs::PointCloud2& c) { c.fields[0].datatype = PointField::FLOAT64; });
  add("y with count 3", "field 'y'", [](sensor_msgs::PointCloud2& c) { c.fields[1].count = 3; });
  add("label as FLOAT32", "field 'label' is not a single UINT32",
      [](sensor_msgs::PointCloud2& c) { c.fields[3].datatype = PointField::FLOAT32; });
  add("truncated data", "shorter than", [](sensor_msgs::PointCloud2& c) { c.data.resize(c.data.size() - 1); });
  add("row_step too small", "shorter than", [](sensor_msgs::PointCloud2& c) { c.row_step = c.point_step; });
  add("big-endian", "big-endian", [](sensor_msgs::PointCloud2& c) { c.is_bigendian = true; });
  add("label beyond point_step", "field 'label' lies beyond point_step",
      [](sensor_msgs::PointCloud2& c) { c.fields[3].offset = c.point_step - 2; });
  for (auto& c : cases)
  {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    xyz.push_back(pcl::PointXYZ(1, 2, 3));  // cleared on failure too
    pcl::PointCloud<pcl::Label> labels;
    bool has_label = true;
    std::string error;
    EXPECT_FALSE(fromLevelledCloud(c.cloud, xyz, labels, has_label, error)) << c.what;
    EXPECT_NE(error.find(c.message), std::string::npos) << c.what << ": '" << error << "'";
    EXPECT_TRUE(xyz.empty()) << c.what;
  }
}

// NaN coordinates pass the conversion (the core leaves them out, test_point_features).
TEST(CloudConversion, NonFinitePointsAreKeptForTheCore)
{
  auto msg = levelled(5, false);
  const float nan = NAN;
  std::memcpy(msg.data.data() + 2 * msg.point_step + 4, &nan, 4);
  msg.is_dense = true;  // a wrong claim: the core checks every point anyway
  pcl::PointCloud<pcl::PointXYZ>::Ptr xyz(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Label> labels;
  bool has_label;
  std::string error;
  ASSERT_TRUE(fromLevelledCloud(msg, *xyz, labels, has_label, error)) << error;
  ASSERT_EQ(xyz->size(), 5u);
  EXPECT_TRUE(std::isnan((*xyz)[2].y));
  const auto r = computeFeatures(xyz, Eigen::Vector3f::Zero(), FeatureParams());
  EXPECT_EQ(r.non_finite, 1);
  EXPECT_EQ(r.index, (pcl::Indices{ 0, 1, 3, 4 }));
}
