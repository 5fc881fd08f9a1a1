#include "andabata_perception/half_turn_grouper.h"

#include <cmath>

namespace andabata_perception
{

HalfTurnGrouper::Event HalfTurnGrouper::addScan(double angle)
{
  if (!started_)
  {
    started_ = true;
    partial_ = true;
    last_raw_ = angle;
    unwrapped_ = angle;
    half_turn_ = static_cast<int64_t>(std::floor(unwrapped_ / M_PI));
    group_size_ = 1;
    return Event::kSameGroup;
  }
  // Unwrap with the shortest signed difference: between two 2D scans (25 ms) the joint turns
  // about 1.4 degrees, far less than pi.
  const double diff = std::remainder(angle - last_raw_, 2.0 * M_PI);
  last_raw_ = angle;
  unwrapped_ += diff;
  const int64_t half_turn = static_cast<int64_t>(std::floor(unwrapped_ / M_PI));
  if (half_turn != half_turn_)
  {
    // A new group is a full half turn only if we crossed exactly one boundary into it.
    partial_ = std::abs(half_turn - half_turn_) != 1;
    half_turn_ = half_turn;
    group_size_ = 1;
    return Event::kNewGroup;
  }
  ++group_size_;
  return Event::kSameGroup;
}

void HalfTurnGrouper::reset()
{
  started_ = false;
  partial_ = true;
  group_size_ = 0;
}

}  // namespace andabata_perception
