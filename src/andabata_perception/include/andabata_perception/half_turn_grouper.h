#pragma once

#include <cstdint>

namespace andabata_perception
{

// Splits the stream of vertical 2D scans into 3D scans, one per half turn of the spinning
// joint `laser_rotation`: the fan covers both sides of the spin axis, so half a turn already
// sees every azimuth. Boundaries fall on multiples of pi of the unwrapped joint angle, so they
// do not depend on when the node started; the first, partial, half turn is reported as such.
class HalfTurnGrouper
{
public:
  enum class Event
  {
    kSameGroup,  // the scan belongs to the current half turn
    kNewGroup,   // the scan starts a new half turn: the previous group is complete
  };

  // angle: joint position at the scan's start (rad), wrapped or not, either spin direction.
  Event addScan(double angle);

  // True while the current group started in the middle of a half turn (first group, or the
  // group after a reset): such a group is not a full 3D scan.
  bool currentGroupIsPartial() const { return partial_; }
  // Number of scans in the current group.
  int currentGroupSize() const { return group_size_; }
  int64_t currentHalfTurn() const { return half_turn_; }
  // The current group will not be a full 3D scan (scans of it were discarded).
  void markPartial() { partial_ = true; }
  // Forget the history (e.g. time jumped backwards): the next scan starts a partial group.
  void reset();

private:
  bool started_ = false;
  bool partial_ = true;
  double last_raw_ = 0.0;
  double unwrapped_ = 0.0;
  int64_t half_turn_ = 0;
  int group_size_ = 0;
};

}  // namespace andabata_perception
