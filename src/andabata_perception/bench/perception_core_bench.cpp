// Benchmark helper of bench/bench_perception.py (not a test). Two modes:
//   perception_core_bench features POINTS.f32 CX CY CZ REPEATS [OUT.f32|- [BACKENDS [OCTREE_RES [FEATURES
//                                  [CONTEXT_RADIUS CONTEXT_CELL]]]]]
//     times computeFeatures on a cloud of float32 x, y, z triples (scan centre CX CY CZ) with
//     each search backend of the comma-separated BACKENDS (default nanoflann), in turn;
//     OUT gets the first backend's result: per classified point, its input index, the features
//     and the valid flag (float32). differing_B: points whose result differs from the first's.
//     FEATURES: comma-separated features to compute (default all; the others stay 0).
//     CONTEXT_RADIUS, CONTEXT_CELL: of the context features (m; default FeatureParams').
//   perception_core_bench assembler REPEATS
//     times the per-2D-scan work of the scan_assembler: two TF lookups (tf2::BufferCore, a
//     moving odom -> base_link -> laser_link chain) and the per-beam projection of 1081 beams.
// Prints one JSON object with the median milliseconds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>

#include "andabata_perception/point_features.h"
#include "andabata_perception/scan_projection.h"

namespace
{
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<std::string> split(const std::string& list)
{
  std::vector<std::string> out;
  std::string item;
  std::stringstream in(list);
  while (std::getline(in, item, ','))
    out.push_back(item);
  return out;
}

// Points whose valid flag or features differ between two results on the same cloud.
size_t differing(const andabata_perception::FeatureResult& a, const andabata_perception::FeatureResult& b)
{
  if (a.index != b.index)
    return std::max(a.index.size(), b.index.size());
  size_t n = 0;
  for (size_t j = 0; j < a.index.size(); ++j)
  {
    bool same = a.points[j].valid == b.points[j].valid;
    for (int f = 0; same && f < andabata_perception::kNumFeatures; ++f)
      same = a.points[j].feature[f] == b.points[j].feature[f];
    n += same ? 0 : 1;
  }
  return n;
}

int features(int argc, char** argv)
{
  if (argc < 7)
  {
    std::cerr << "usage: perception_core_bench features POINTS.f32 CX CY CZ REPEATS [OUT.f32 [BACKENDS [OCTREE_RES "
                 "[FEATURES [CONTEXT_RADIUS CONTEXT_CELL]]]]]\n";
    return 2;
  }
  std::ifstream in(argv[2], std::ios::binary | std::ios::ate);
  if (!in)
  {
    std::cerr << "cannot read " << argv[2] << "\n";
    return 2;
  }
  const size_t size = in.tellg();
  in.seekg(0);
  std::vector<float> data(size / sizeof(float));
  in.read(reinterpret_cast<char*>(data.data()), data.size() * sizeof(float));
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (size_t i = 0; i + 2 < data.size(); i += 3)
    cloud->push_back(pcl::PointXYZ(data[i], data[i + 1], data[i + 2]));
  const Eigen::Vector3f centre(std::stof(argv[3]), std::stof(argv[4]), std::stof(argv[5]));
  const int repeats = std::max(1, std::stoi(argv[6]));
  const std::string out_file = argc > 7 ? argv[7] : "-";
  const std::vector<std::string> names = split(argc > 8 ? argv[8] : "nanoflann");
  andabata_perception::FeatureParams params;  // the defaults = config/perception.yaml
  params.threads = 2;
  if (argc > 9)
    params.octree_resolution = std::stod(argv[9]);
  if (argc > 10)  // the features to compute, as the node does for its configured ones
  {
    params.wanted = 0;
    for (const auto& name : split(argv[10]))
    {
      const int id = andabata_perception::featureIndex(name);
      if (id < 0)
      {
        std::cerr << "unknown feature " << name << "\n";
        return 2;
      }
      params.wanted |= 1u << id;
    }
  }
  if (argc > 12)
  {
    params.context_radius = std::stod(argv[11]);
    params.context_cell = std::stod(argv[12]);
  }
  std::vector<andabata_perception::SearchBackend> backends;
  for (const auto& name : names)
  {
    andabata_perception::SearchBackend b;
    if (!andabata_perception::parseSearchBackend(name, b))
    {
      std::cerr << "unknown backend " << name << "\n";
      return 2;
    }
    backends.push_back(b);
  }
  // Round robin over the backends, so that a burst of load on a shared machine falls on all of them.
  std::vector<std::vector<double>> ms(backends.size());
  std::vector<andabata_perception::FeatureResult> results(backends.size());
  for (int r = 0; r < repeats; ++r)
  {
    for (size_t b = 0; b < backends.size(); ++b)
    {
      params.search_backend = backends[b];
      const auto t0 = Clock::now();
      results[b] = andabata_perception::computeFeatures(cloud, centre, params);
      ms[b].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
  }
  const auto& result = results.front();
  if (out_file != "-")
  {
    std::ofstream out(out_file, std::ios::binary);
    for (size_t j = 0; j < result.index.size(); ++j)
    {
      std::vector<float> row = { float(result.index[j]) };
      row.insert(row.end(), result.points[j].feature, result.points[j].feature + andabata_perception::kNumFeatures);
      row.push_back(result.points[j].valid);
      out.write(reinterpret_cast<const char*>(row.data()), row.size() * sizeof(float));
    }
  }
  size_t valid = 0;
  for (const auto& p : result.points)
    valid += p.valid;
  std::printf("{\"points\": %zu, \"classified\": %zu, \"valid\": %zu, \"features_ms\": %.3f", cloud->size(),
              result.index.size(), valid, median(ms.front()));
  for (size_t b = 0; b < backends.size(); ++b)
    std::printf(", \"features_ms_%s\": %.3f, \"differing_%s\": %zu", names[b].c_str(), median(ms[b]),
                names[b].c_str(), differing(result, results[b]));
  std::printf(", \"nanoflann_impl\": \"%s\"}\n",
              andabata_perception::pclHasKdTreeNanoflann() ? "pcl::search::KdTreeNanoflann" : "NanoflannSearch");
  return 0;
}

geometry_msgs::TransformStamped stamped(const std::string& parent, const std::string& child, double t,
                                        const Eigen::Isometry3d& pose)
{
  geometry_msgs::TransformStamped msg = tf2::eigenToTransform(pose);
  msg.header.frame_id = parent;
  msg.header.stamp = ros::Time(t);
  msg.child_frame_id = child;
  return msg;
}

int assembler(int argc, char** argv)
{
  const int repeats = argc > 2 ? std::max(1, std::stoi(argv[2])) : 200;
  tf2::BufferCore buffer(ros::Duration(30.0));
  // 10 s of a robot driving and a scanner spinning: odom -> base_link at 50 Hz, base_link ->
  // laser_link at 100 Hz, as the odometry node and robot_state_publisher publish them.
  for (int i = 0; i <= 1000; ++i)
  {
    const double t = 1.0 + i * 0.01;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(0.3 * t, 0.0, 0.0);
    base.linear() = Eigen::AngleAxisd(0.05 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    if (i % 2 == 0)
      buffer.setTransform(stamped("odom", "base_link", t, base), "bench");
    Eigen::Isometry3d laser = Eigen::Isometry3d::Identity();
    laser.translation() = Eigen::Vector3d(0.0, 0.0, 0.73);
    laser.linear() = (Eigen::AngleAxisd(M_PI / 3.3 * t, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitY()))
                         .toRotationMatrix();
    buffer.setTransform(stamped("base_link", "laser_link", t, laser), "bench");
  }
  andabata_perception::LaserScanData scan;
  scan.angle_min = -0.75 * M_PI;
  scan.angle_increment = 1.5 * M_PI / 1080.0;
  scan.time_increment = 0.025 / 1440.0;
  scan.range_min = 0.1;
  scan.range_max = 15.0;
  for (int i = 0; i < 1081; ++i)
    scan.ranges.push_back(i % 7 == 0 ? INFINITY : float(1.0 + 0.01 * (i % 500)));
  std::vector<double> ms;
  std::vector<andabata_perception::ProjectedPoint> cloud;
  for (int r = 0; r < repeats; ++r)
  {
    const double t = 2.0 + (r % 300) * 0.025;
    const auto t0 = Clock::now();
    const Eigen::Isometry3d first = tf2::transformToEigen(buffer.lookupTransform("odom", "laser_link", ros::Time(t)));
    const Eigen::Isometry3d last = tf2::transformToEigen(
        buffer.lookupTransform("odom", "laser_link", ros::Time(t + andabata_perception::scanDuration(scan))));
    andabata_perception::projectScan(scan, first, last, cloud);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (cloud.size() > 200000)
      cloud.clear();
  }
  std::printf("{\"assembler_ms_per_scan2d\": %.4f}\n", median(ms));
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "features")
    return features(argc, argv);
  if (mode == "assembler")
    return assembler(argc, argv);
  std::cerr << "usage: perception_core_bench features|assembler ...\n";
  return 2;
}
