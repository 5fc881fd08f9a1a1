#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "andabata_perception/scan_projection.h"

using namespace andabata_perception;

namespace
{
constexpr double kHeight = 0.73;                          // optical centre above the ground (m)
constexpr double kSpinRate = M_PI / 3.3;                  // rad/s: half a turn per 3D scan
constexpr int kBeams = 1081;
constexpr double kTimeIncrement = 0.025 / 1440.0;         // s per beam (40 Hz, 1440 steps/turn)

// Sensor pose in the levelled frame: base tilted by `roll` about x, scanner column spinning
// about the base's z axis; laser x = spin axis (up), scanning plane = laser x-y.
Eigen::Isometry3d sensorPose(double roll, double spin, const Eigen::Vector3d& base_position)
{
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = base_position;
  base.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d column = Eigen::Isometry3d::Identity();
  column.translation() = Eigen::Vector3d(0.0, 0.0, kHeight);
  column.linear() = Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d laser = Eigen::Isometry3d::Identity();
  // laser x along column z (up), laser y along column y: rotate -90 deg about y.
  laser.linear() = Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return base * column * laser;
}

// Ranges of a flat ground z = 0 seen from beam poses interpolated along the scan.
LaserScanData flatGroundScan(const Eigen::Isometry3d& first, const Eigen::Isometry3d& last)
{
  LaserScanData scan;
  scan.angle_min = -3.0 * M_PI / 4.0;
  scan.angle_increment = 1.5 * M_PI / (kBeams - 1);
  scan.time_increment = kTimeIncrement;
  scan.range_min = 0.1;
  scan.range_max = 30.0;
  scan.ranges.resize(kBeams);
  for (int i = 0; i < kBeams; ++i)
  {
    const Eigen::Isometry3d pose = interpolatePose(first, last, double(i) / (kBeams - 1));
    const double a = scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector3d dir = pose.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    const double oz = pose.translation().z();
    const double t = dir.z() < -1e-6 ? -oz / dir.z() : std::numeric_limits<double>::infinity();
    scan.ranges[i] = t <= scan.range_max ? float(t) : std::numeric_limits<float>::infinity();
  }
  return scan;
}
}  // namespace

TEST(ScanProjection, BeamAngleZeroLiesOnSensorX)
{
  LaserScanData scan;
  scan.angle_min = 0.0;
  scan.angle_increment = M_PI / 2.0;
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.ranges = { 2.0f, 3.0f };
  std::vector<ProjectedPoint> out;
  projectScan(scan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].position.x(), 2.0, 1e-6);
  EXPECT_NEAR(out[1].position.y(), 3.0, 1e-6);
  EXPECT_EQ(out[1].beam, 1);
}

TEST(ScanProjection, DropsInvalidRanges)
{
  LaserScanData scan;
  scan.angle_increment = 0.01;
  scan.range_min = 0.1;
  scan.range_max = 15.0;
  scan.ranges = { std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                  -std::numeric_limits<float>::infinity(), 0.05f, 16.0f, 5.0f };
  std::vector<ProjectedPoint> out;
  projectScan(scan, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].beam, 5);
}

// Robot tilted 15 degrees on flat ground, scanner spinning, robot driving at 0.3 m/s: a whole
// half turn of scans projected with per-beam poses lies flat in the levelled frame.
TEST(ScanProjection, TiltedRobotGivesFlatLevelledCloud)
{
  const double roll = 15.0 * M_PI / 180.0;
  const Eigen::Vector3d velocity(0.3, 0.0, 0.0);
  std::vector<ProjectedPoint> cloud;
  double max_sensor_frame_z = 0.0;
  for (int s = 0; s < 132; ++s)
  {
    const double t0 = s * 0.025;
    const double t1 = t0 + (kBeams - 1) * kTimeIncrement;
    // Base on the ground tilted about x: its origin stays on z = 0 (pivoting on a wheel line).
    const Eigen::Isometry3d first = sensorPose(roll, kSpinRate * t0, velocity * t0);
    const Eigen::Isometry3d last = sensorPose(roll, kSpinRate * t1, velocity * t1);
    const LaserScanData scan = flatGroundScan(first, last);
    std::vector<ProjectedPoint> pts;
    projectScan(scan, first, last, pts);
    // Without levelling (points in the tilted base frame) the ground would not be flat.
    for (const auto& p : pts)
    {
      const Eigen::Vector3d in_base =
          Eigen::AngleAxisd(-roll, Eigen::Vector3d::UnitX()) * (p.position.cast<double>() - velocity * t0);
      max_sensor_frame_z = std::max(max_sensor_frame_z, std::abs(in_base.z()));
    }
    cloud.insert(cloud.end(), pts.begin(), pts.end());
  }
  ASSERT_GT(cloud.size(), 20000u);
  double max_abs_z = 0.0;
  for (const auto& p : cloud)
    max_abs_z = std::max(max_abs_z, double(std::abs(p.position.z())));
  EXPECT_LT(max_abs_z, 0.05);
  EXPECT_GT(max_sensor_frame_z, 0.5);  // the test would catch a cloud left in the robot frame
}

// Interpolating per beam matters: one pose for the whole scan puts the end of a fast-spinning
// scan off the ground.
TEST(ScanProjection, InterpolatesBetweenFirstAndLastPose)
{
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  b.linear() = Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  LaserScanData scan;
  scan.angle_increment = 0.0;
  scan.time_increment = 0.001;
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.ranges = { 1.0f, 1.0f, 1.0f };
  std::vector<ProjectedPoint> out;
  projectScan(scan, a, b, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[0].position.x(), 1.0, 1e-6);
  EXPECT_NEAR(out[2].position.x(), 1.0, 1e-6);  // origin moved to x = 1, beam turned to +y
  EXPECT_NEAR(out[2].position.y(), 1.0, 1e-6);
  EXPECT_NEAR(out[1].position.x(), 0.5 + std::cos(M_PI / 4.0), 1e-5);
  EXPECT_NEAR(out[1].position.y(), std::sin(M_PI / 4.0), 1e-5);
}
