#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "andabata_perception/half_turn_grouper.h"

using andabata_perception::HalfTurnGrouper;

namespace
{
// Feeds `count` scans at a constant joint speed; returns the sizes of the groups that
// completed, with the partiality of each.
struct Group
{
  int size;
  bool partial;
};

std::vector<Group> feed(double start, double step, int count, bool wrap)
{
  HalfTurnGrouper grouper;
  std::vector<Group> groups;
  for (int i = 0; i < count; ++i)
  {
    double angle = start + i * step;
    if (wrap)
      angle = std::remainder(angle, 2.0 * M_PI);  // as a driver reporting [-pi, pi] would
    const bool partial = grouper.currentGroupIsPartial();
    const int size = grouper.currentGroupSize();
    if (grouper.addScan(angle) == HalfTurnGrouper::Event::kNewGroup)
      groups.push_back({ size, partial });
  }
  return groups;
}
}  // namespace

// 132 scans per half turn (3.3 s at 40 Hz): the first group is partial, every later one full.
TEST(HalfTurnGrouper, GroupsHalfTurns)
{
  const double step = M_PI / 132.0;
  const auto groups = feed(0.3, step, 132 * 5, false);
  ASSERT_EQ(groups.size(), 5u);
  EXPECT_TRUE(groups[0].partial);
  for (size_t i = 1; i < groups.size(); ++i)
  {
    EXPECT_FALSE(groups[i].partial);
    EXPECT_EQ(groups[i].size, 132);
  }
}

TEST(HalfTurnGrouper, WrappedAnglesGiveTheSameGroups)
{
  const double step = M_PI / 132.0;
  const auto a = feed(0.3, step, 132 * 6, false);
  const auto b = feed(0.3, step, 132 * 6, true);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i].size, b[i].size);
}

TEST(HalfTurnGrouper, SpinsEitherWay)
{
  const double step = -M_PI / 100.0;
  const auto groups = feed(1.0, step, 100 * 4, true);
  ASSERT_GE(groups.size(), 3u);
  for (size_t i = 1; i < groups.size(); ++i)
    EXPECT_EQ(groups[i].size, 100);
}

TEST(HalfTurnGrouper, ResetStartsAPartialGroup)
{
  HalfTurnGrouper grouper;
  for (int i = 0; i < 300; ++i)
    grouper.addScan(i * M_PI / 132.0);
  EXPECT_FALSE(grouper.currentGroupIsPartial());
  grouper.reset();
  grouper.addScan(0.1);
  EXPECT_TRUE(grouper.currentGroupIsPartial());
  EXPECT_EQ(grouper.currentGroupSize(), 1);
}
