#pragma once
// Which start shifts of one drone after another make their buffers clash, found without scanning
// every shift over both whole flights. A shift of m grid steps pairs piece ka of the first track
// with piece ka - m * p of the second (p intervals per step), so each pair of pieces decides one
// shift: only pairs whose boxes meet (found block by block) are tested, and the hovers before and
// after each flight turn into thresholds on the shift. The answer equals clash_at_shift for every
// shift; refine_pair_delay rests on it.
#include <cstdint>

#include "windres/schedule/exact_compatibility.hpp"

namespace windres {

// A track's broad phase for one compatibility mode: each piece's box holds every buffer the mode
// tests (safety; and wind in full mode), each block's box its pieces' boxes.
class TrackBoxes {
 public:
  static constexpr long kBlock = 32;
  TrackBoxes(const ExactPairCheck& check, const IntervalTrack& track, Compatibility mode);
  long count() const { return static_cast<long>(pieces_.size()); }
  const Box& piece(long k) const { return pieces_[k]; }
  const Box& block(long b) const { return blocks_[b]; }
  long blocks() const { return static_cast<long>(blocks_.size()); }
  const Box& start() const { return start_; }
  const Box& goal() const { return goal_; }

 private:
  std::vector<Box> pieces_, blocks_;
  Box start_, goal_;
};

// Does track b started m steps after track a clash with it? Hover clashes (a flying or parked
// while b waits at its start or has arrived, and the reverse) are thresholds on m found once; the
// flights are compared at one shift through block boxes, so a shift costs about count / kBlock box
// tests where the tracks stay apart.
class ShiftClashes {
 public:
  ShiftClashes(const ExactPairCheck& check, const IntervalTrack& a, const TrackBoxes& boxes_a, const IntervalTrack& b,
               const TrackBoxes& boxes_b, Compatibility mode);
  bool at(std::int64_t shift) const;
  // The largest clashing shift below `top`, or -1.
  std::int64_t largest_below(std::int64_t top) const;

 private:
  bool hovers_clash(long d) const;
  bool flights_clash(long d) const;
  const ExactPairCheck& check_;
  const IntervalTrack &a_, &b_;
  const TrackBoxes &boxes_a_, &boxes_b_;
  Compatibility mode_;
  bool goals_clash_, a_goal_meets_b_start_;
  long first_at_b_start_, last_at_b_goal_, last_at_a_goal_;  // clashing pieces, -1 if none
};

}  // namespace windres
