// The half turn as a range image (HalfTurnAssembly) and the no-return regions found in it.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "andabata_perception/half_turn_assembly.h"
#include "andabata_perception/no_return_regions.h"

using namespace andabata_perception;

namespace
{
constexpr double kHeight = 0.75;       // m, optical centre above the flat ground z = 0
constexpr int kBeams = 1081;           // 270 deg at 0.25 deg
constexpr int kScans = 132;            // 2D scans of a half turn (3.3 s at 40 Hz)
constexpr double kTimeIncrement = 0.025 / 1440.0;
constexpr double kRangeMax = 15.0;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

struct Disc
{
  double x, y, radius;
  bool contains(double px, double py, double margin = 0.0) const
  {
    return std::hypot(px - x, py - y) <= radius + margin;
  }
};

// Sensor pose of a level robot at the origin with the scanner column turned by `spin`
// (laser x along the spin axis, scanning plane vertical, as in the URDF).
Eigen::Isometry3d sensorPose(double spin)
{
  Eigen::Isometry3d column = Eigen::Isometry3d::Identity();
  column.translation() = Eigen::Vector3d(0.0, 0.0, kHeight);
  column.linear() = Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d laser = Eigen::Isometry3d::Identity();
  laser.linear() = Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return column * laser;
}

LaserScanData emptyScan()
{
  LaserScanData scan;
  scan.angle_min = -3.0 * M_PI / 4.0;
  scan.angle_max = 3.0 * M_PI / 4.0;
  scan.angle_increment = 1.5 * M_PI / (kBeams - 1);
  scan.time_increment = kTimeIncrement;
  scan.range_min = 0.1;
  scan.range_max = kRangeMax;
  scan.ranges.assign(kBeams, kInf);
  return scan;
}

// A synthetic half turn over flat ground: every beam ray-cast from its own pose; beams whose
// ground hit lies in a puddle come back empty (+Inf), as do beams that meet no ground in range.
struct SyntheticTurn
{
  double slope_x = 0.0;  // ground z = slope_x * x (the robot stands at x = 0 on it)
  double max_incidence = M_PI / 2.0;  // rad: beams meeting the ground more grazing than this do not return
  std::vector<Disc> puddles;
  HalfTurnAssembly turn;
  std::vector<LaserScanData> scans;
  std::vector<std::vector<Eigen::Vector3d>> ground_hit;  // per row and beam; NaN when none in range
  std::vector<std::vector<bool>> in_puddle;

  void build(const std::function<void(int row, int beam, double distance, float& range)>& edit = nullptr)
  {
    turn.clear();
    for (int row = 0; row < kScans; ++row)
    {
      const double spin = M_PI * row / kScans;
      const double spin_last = M_PI * (row + (kBeams - 1) * kTimeIncrement / 0.025) / kScans;
      const Eigen::Isometry3d first = sensorPose(spin), last = sensorPose(spin_last);
      LaserScanData scan = emptyScan();
      ground_hit.emplace_back(kBeams, Eigen::Vector3d::Constant(std::nan("")));
      in_puddle.emplace_back(kBeams, false);
      for (int i = 0; i < kBeams; ++i)
      {
        Eigen::Vector3d o, d;
        beamRay(scan, first, last, i, o, d);
        // ground plane n . x = 0 with n = (-slope_x, 0, 1)
        const Eigen::Vector3d n = Eigen::Vector3d(-slope_x, 0.0, 1.0).normalized();
        if (n.dot(d) >= -1e-9)
          continue;  // sky
        const double s = -n.dot(o) / n.dot(d);
        if (s > kRangeMax || std::acos(-n.dot(d)) > max_incidence)
          continue;
        const Eigen::Vector3d p = o + s * d;
        ground_hit[row][i] = p;
        bool wet = false;
        for (const Disc& disc : puddles)
          wet = wet || disc.contains(p.x(), p.y());
        in_puddle[row][i] = wet;
        scan.ranges[i] = wet ? kInf : float(s);
        if (edit)
          edit(row, i, std::hypot(p.x() - o.x(), p.y() - o.y()), scan.ranges[i]);
      }
      std::string error;
      ASSERT_TRUE(turn.addScan(scan, first, last, nullptr, error)) << error;
      scans.push_back(scan);
    }
  }
};
}  // namespace

TEST(RangeImage, SizeAndNanLayoutOfASyntheticHalfTurn)
{
  SyntheticTurn s;
  s.build([](int row, int beam, double, float& range) {
    if (beam == 700 && row % 10 == 0)
      range = kNan;  // erroneous measurement
    if (beam == 701 && row % 10 == 0)
      range = 0.05f;  // closer than range_min
  });
  const cv::Mat image = s.turn.rangeImage();
  const cv::Mat none = s.turn.noReturnMask();
  ASSERT_EQ(image.rows, kScans);
  ASSERT_EQ(image.cols, kBeams);
  ASSERT_EQ(image.type(), CV_32FC1);
  ASSERT_EQ(none.size(), image.size());
  ASSERT_EQ(none.type(), CV_8UC1);
  size_t valid = 0;
  for (int r = 0; r < kScans; ++r)
    for (int c = 0; c < kBeams; ++c)
    {
      const float range = s.scans[r].ranges[c];
      const bool ok = std::isfinite(range) && range >= 0.1f && range <= kRangeMax;
      valid += ok ? 1 : 0;
      if (ok)
        EXPECT_EQ(image.at<float>(r, c), range);
      else
        EXPECT_TRUE(std::isnan(image.at<float>(r, c))) << r << " " << c;
      // no return only for +Inf: NaN (erroneous) and too close are not "nothing there"
      EXPECT_EQ(none.at<uint8_t>(r, c) != 0, std::isinf(range) && range > 0) << r << " " << c;
    }
  // Row r is the r-th scan, column c its c-th beam: the upward beam (angle 0, column 540)
  // never returns, the lowest beams (+-135 deg, 45 deg below the horizon) hit the ground at
  // kHeight / sin(45 deg).
  for (int r = 0; r < kScans; ++r)
  {
    EXPECT_TRUE(std::isnan(image.at<float>(r, kBeams / 2)));
    EXPECT_NEAR(image.at<float>(r, 0), kHeight / std::sin(M_PI / 4.0), 1e-3);
    EXPECT_NEAR(image.at<float>(r, kBeams - 1), kHeight / std::sin(M_PI / 4.0), 1e-3);
  }
  EXPECT_EQ(s.turn.cloud().size(), valid);
  EXPECT_EQ(s.turn.rows(), kScans);
  EXPECT_FALSE(s.turn.hasLabels());
}

TEST(RangeImage, RejectsAScanWithAnotherBeamLayout)
{
  HalfTurnAssembly turn;
  LaserScanData scan = emptyScan();
  scan.ranges.assign(kBeams, 2.0f);
  std::string error;
  ASSERT_TRUE(turn.addScan(scan, sensorPose(0.0), sensorPose(0.0), nullptr, error));
  LaserScanData shorter = scan;
  shorter.ranges.resize(kBeams - 1);
  EXPECT_FALSE(turn.addScan(shorter, sensorPose(0.0), sensorPose(0.0), nullptr, error));
  EXPECT_NE(error.find("1080 beams"), std::string::npos) << error;
  LaserScanData shifted = scan;
  shifted.angle_min += 0.01;
  EXPECT_FALSE(turn.addScan(shifted, sensorPose(0.0), sensorPose(0.0), nullptr, error));
  EXPECT_EQ(turn.rows(), 1);
  EXPECT_EQ(turn.rangeImage().rows, 1);
  EXPECT_EQ(turn.cloud().size(), size_t(kBeams));
}

TEST(RangeImage, LabelsOfLaterScansLeaveEarlierPointsUnlabelled)
{
  HalfTurnAssembly turn(7);
  LaserScanData scan = emptyScan();
  scan.ranges.assign(kBeams, 2.0f);
  std::vector<uint8_t> labels(kBeams, 1);
  std::string error;
  ASSERT_TRUE(turn.addScan(scan, sensorPose(0.0), sensorPose(0.0), nullptr, error));
  ASSERT_TRUE(turn.addScan(scan, sensorPose(0.1), sensorPose(0.1), labels.data(), error));
  ASSERT_TRUE(turn.hasLabels());
  EXPECT_EQ(turn.cloud().points.front().label, 7u);
  EXPECT_EQ(turn.cloud().points.back().label, 1u);
  turn.clear();
  EXPECT_EQ(turn.rows(), 0);
  EXPECT_FALSE(turn.hasLabels());
  EXPECT_TRUE(turn.cloud().empty());
}

TEST(ScanCheck, NamesWrongSizesAndBadFields)
{
  LaserScanData scan = emptyScan();
  EXPECT_EQ(checkScan(scan), "");
  scan.ranges.resize(1000);
  std::string kind;
  EXPECT_NE(checkScan(scan, &kind).find("1000 ranges"), std::string::npos) << checkScan(scan);
  EXPECT_EQ(kind, "size");
  scan = emptyScan();
  scan.angle_increment = 0.0;
  EXPECT_NE(checkScan(scan).find("angle_increment"), std::string::npos);
  scan = emptyScan();
  scan.time_increment = std::nan("");
  EXPECT_NE(checkScan(scan).find("time_increment"), std::string::npos);
  scan = emptyScan();
  scan.range_max = 0.05;
  EXPECT_NE(checkScan(scan).find("range_min"), std::string::npos);
  scan = emptyScan();
  scan.angle_max = kNan;
  EXPECT_NE(checkScan(scan).find("non-finite"), std::string::npos);
  scan = emptyScan();
  scan.ranges[3] = kNan;
  scan.ranges[4] = kNan;
  EXPECT_EQ(checkScan(scan), "");  // NaN ranges are per-beam errors, the scan itself is usable
  EXPECT_EQ(countNanRanges(scan), 2);
  scan = emptyScan();
  scan.ranges[5] = -std::numeric_limits<float>::infinity();  // REP 117: too close, usable
  EXPECT_EQ(checkScan(scan), "");
  scan.ranges[7] = -1.0f;
  scan.ranges[9] = -0.5f;
  EXPECT_NE(checkScan(scan, &kind).find("2 of 1081 ranges are negative (beam 7: -1 m)"), std::string::npos)
      << checkScan(scan);
  EXPECT_EQ(kind, "negative_ranges");
}

TEST(NoReturnRegions, FindsThePuddleNotDropoutsSkyOrFarBeams)
{
  SyntheticTurn s;
  const Disc puddle{ 2.8, 0.3, 0.9 };  // seen in the middle rows, 1.9-3.7 m away
  const Disc far_puddle{ -6.5, 0.0, 1.0 };  // beyond max_distance
  s.puddles = { puddle, far_puddle };
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<int, int>> dropouts;
  s.build([&](int row, int beam, double distance, float& range) {
    if (!std::isfinite(range))
      return;
    // Isolated single-beam dropouts on dry ground within range, one in ~50.
    if (distance < 3.5 && u(rng) < 0.02)
    {
      range = kInf;
      dropouts.emplace_back(row, beam);
    }
    // Grazing incidence beyond 3.5 m: a third of the returns lost at random.
    if (distance >= 3.5 && u(rng) < 0.33)
      range = kInf;
  });
  ASSERT_GT(dropouts.size(), 100u);

  NoReturnParams params;  // max_distance 4 m, 3 x 3 opening, 40 px
  ASSERT_EQ(checkNoReturnParams(params), "");
  const NoReturnRegions found = findNoReturnRegions(s.turn, params);
  ASSERT_TRUE(found.ground_known);
  EXPECT_NEAR(found.ground_height, 0.0, 1e-3);
  EXPECT_EQ(found.regions, 1);
  ASSERT_FALSE(found.points.empty());
  for (const auto& p : found.points)
  {
    // a dropout next to the puddle's edge is part of it: one beam step (< 0.1 m here) beyond
    EXPECT_TRUE(puddle.contains(p.x(), p.y(), 0.15)) << p.transpose();
    EXPECT_NEAR(p.z(), 0.0, 1e-4);
  }
  // Every puddle beam within max_distance and clear of the border of the opening is found.
  int puddle_beams = 0, found_beams = 0;
  for (int r = 0; r < kScans; ++r)
    for (int c = 0; c < kBeams; ++c)
    {
      if (!s.in_puddle[r][c] || !puddle.contains(s.ground_hit[r][c].x(), s.ground_hit[r][c].y()))
        continue;
      ++puddle_beams;
      found_beams += found.mask.at<uint8_t>(r, c) ? 1 : 0;
    }
  EXPECT_GT(puddle_beams, 500);
  EXPECT_GE(found_beams, 0.9 * puddle_beams) << found_beams << " of " << puddle_beams;
  EXPECT_EQ(size_t(cv::countNonZero(found.mask)), found.points.size());
  // Dropouts on dry ground, not touching the puddle in the image, are never reported.
  int isolated = 0;
  for (const auto& rc : dropouts)
  {
    bool near_puddle = false;
    for (int r = std::max(0, rc.first - 2); r <= std::min(kScans - 1, rc.first + 2); ++r)
      for (int c = std::max(0, rc.second - 2); c <= std::min(kBeams - 1, rc.second + 2); ++c)
        near_puddle = near_puddle || s.in_puddle[r][c];
    if (near_puddle)
      continue;
    ++isolated;
    EXPECT_EQ(found.mask.at<uint8_t>(rc.first, rc.second), 0) << rc.first << " " << rc.second;
  }
  EXPECT_GT(isolated, 100);
  // Sky beams (above the horizon) never returned, and none is in the mask.
  for (int r = 0; r < kScans; ++r)
    for (int c = 0; c < kBeams; ++c)
    {
      if (std::isnan(s.ground_hit[r][c].x()))
      {
        ASSERT_EQ(found.mask.at<uint8_t>(r, c), 0);
      }
    }
}

TEST(NoReturnRegions, NothingWithoutGroundOrOnDryGround)
{
  SyntheticTurn dry;
  dry.build();
  const NoReturnRegions none = findNoReturnRegions(dry.turn, NoReturnParams());
  ASSERT_TRUE(none.ground_known);
  EXPECT_EQ(none.regions, 0);
  EXPECT_TRUE(none.points.empty());
  EXPECT_EQ(cv::countNonZero(none.candidates), 0);

  // Nothing returned at all: the ground height is unknown, nothing is guessed.
  SyntheticTurn blind;
  blind.build([](int, int, double, float& range) { range = kInf; });
  const NoReturnRegions unknown = findNoReturnRegions(blind.turn, NoReturnParams());
  EXPECT_FALSE(unknown.ground_known);
  EXPECT_TRUE(unknown.points.empty());
}

TEST(NoReturnRegions, ParameterCheckNamesTheBadOne)
{
  NoReturnParams p;
  p.max_distance = -1.0;
  EXPECT_NE(checkNoReturnParams(p).find("max_distance"), std::string::npos);
  p = NoReturnParams();
  p.open_cols = 0;
  EXPECT_NE(checkNoReturnParams(p).find("open_cols"), std::string::npos);
  p = NoReturnParams();
  p.min_depression = 2.0;
  EXPECT_NE(checkNoReturnParams(p).find("min_depression"), std::string::npos);
}

TEST(NoReturnRegions, NoHolesOnASlopeFallingAway)
{
  // The robot stands level on a 12 deg slope (the scanner 0.75 m above it): downhill, beams
  // meet the ground at grazing incidence and beyond 80 deg of incidence nothing returns. A flat
  // ground plane through the robot would expect those beams to land 2.5-4 m away; the ground
  // line of each scan says they run above the falling slope.
  SyntheticTurn slope;
  slope.slope_x = std::tan(12.0 * M_PI / 180.0);
  slope.max_incidence = 80.0 * M_PI / 180.0;
  slope.build();
  const NoReturnRegions found = findNoReturnRegions(slope.turn, NoReturnParams());
  EXPECT_EQ(found.regions, 0);
  EXPECT_TRUE(found.points.empty()) << found.points.size() << " points, first " << found.points.front().transpose();

  // The same slope with a puddle on it downhill, 3 m away: found, on the slope.
  SyntheticTurn wet;
  wet.slope_x = slope.slope_x;
  wet.puddles = { Disc{ -3.0, 0.3, 0.8 } };
  wet.build();
  const NoReturnRegions puddle = findNoReturnRegions(wet.turn, NoReturnParams());
  EXPECT_EQ(puddle.regions, 1);
  ASSERT_GT(puddle.points.size(), 200u);
  for (const auto& p : puddle.points)
  {
    EXPECT_TRUE(wet.puddles[0].contains(p.x(), p.y(), 0.15)) << p.transpose();
    EXPECT_NEAR(p.z(), wet.slope_x * p.x(), 0.05);
  }
}
