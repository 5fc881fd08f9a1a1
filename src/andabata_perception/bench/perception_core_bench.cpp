// Times the feature computation of the core on a cloud read from a binary file of float32
// x, y, z triples (written by bench_perception.py). Prints one JSON object.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include "andabata_perception/point_features.h"

int main(int argc, char** argv)
{
  if (argc < 6)
  {
    std::cerr << "usage: perception_core_bench POINTS.f32 CX CY CZ REPEATS [RADIUS]\n";
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in)
  {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 2;
  }
  in.seekg(0, std::ios::end);
  const size_t size = in.tellg();
  in.seekg(0);
  std::vector<float> data(size / sizeof(float));
  in.read(reinterpret_cast<char*>(data.data()), data.size() * sizeof(float));
  std::vector<Eigen::Vector3f> pts(data.size() / 3);
  for (size_t i = 0; i < pts.size(); ++i)
    pts[i] = Eigen::Vector3f(data[3 * i], data[3 * i + 1], data[3 * i + 2]);
  const Eigen::Vector3f centre(std::stof(argv[2]), std::stof(argv[3]), std::stof(argv[4]));
  const int repeats = std::max(1, std::stoi(argv[5]));
  andabata_perception::FeatureParams params;
  if (argc > 6)
    params.search_radius = std::stod(argv[6]);
  std::vector<double> ms;
  size_t valid = 0, classified = 0;
  for (int r = 0; r < repeats; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = andabata_perception::computeFeatures(pts, centre, params);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    classified = result.index.size();
    valid = std::count(result.valid.begin(), result.valid.end(), 1);
  }
  std::sort(ms.begin(), ms.end());
  std::printf("{\"points\": %zu, \"classified\": %zu, \"valid\": %zu, \"features_ms\": %.3f}\n", pts.size(),
              classified, valid, ms[ms.size() / 2]);
  return 0;
}
