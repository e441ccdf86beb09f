#include "windres/schedule/shift_clashes.hpp"

#include <algorithm>

namespace windres {

namespace {

Box piece_box(const ExactPairCheck& check, const IntervalTrack::Piece& p, Compatibility mode) {
  Box box = check.safety_box(p);
  if (mode == Compatibility::Full) box.cover(check.wind_box(p));
  return box;
}

// First (or, with `last`, final) flight piece of `track` whose buffers clash with a hover.
long clashing_piece(const ExactPairCheck& check, const IntervalTrack& track, const TrackBoxes& boxes,
                    const IntervalTrack::Piece& hover, const Box& hover_box, Compatibility mode, bool last) {
  const long blocks = boxes.blocks();
  for (long i = 0; i < blocks; ++i) {
    const long blk = last ? blocks - 1 - i : i;
    if (!boxes.block(blk).meets(hover_box)) continue;
    const long lo = blk * TrackBoxes::kBlock, hi = std::min(track.count(), lo + TrackBoxes::kBlock);
    for (long j = 0; j < hi - lo; ++j) {
      const long k = last ? hi - 1 - j : lo + j;
      if (boxes.piece(k).meets(hover_box) && check.clash(track.at(k), hover, mode)) return k;
    }
  }
  return -1;
}

}  // namespace

TrackBoxes::TrackBoxes(const ExactPairCheck& check, const IntervalTrack& track, Compatibility mode)
    : start_(piece_box(check, track.at(-1), mode)), goal_(piece_box(check, track.at(track.count()), mode)) {
  pieces_.reserve(track.count());
  for (long k = 0; k < track.count(); ++k) {
    pieces_.push_back(piece_box(check, track.at(k), mode));
    if (k % kBlock == 0) blocks_.push_back(pieces_.back());
    else blocks_.back().cover(pieces_.back());
  }
}

ShiftClashes::ShiftClashes(const ExactPairCheck& check, const IntervalTrack& a, const TrackBoxes& boxes_a,
                           const IntervalTrack& b, const TrackBoxes& boxes_b, Compatibility mode)
    : check_(check), a_(a), b_(b), boxes_a_(boxes_a), boxes_b_(boxes_b), mode_(mode) {
  const IntervalTrack::Piece &a_goal = a.at(a.count()), &b_start = b.at(-1), &b_goal = b.at(b.count());
  goals_clash_ = boxes_a.goal().meets(boxes_b.goal()) && check.clash(a_goal, b_goal, mode);
  a_goal_meets_b_start_ = boxes_a.goal().meets(boxes_b.start()) && check.clash(a_goal, b_start, mode);
  first_at_b_start_ = clashing_piece(check, a, boxes_a, b_start, boxes_b.start(), mode, false);
  last_at_b_goal_ = clashing_piece(check, a, boxes_a, b_goal, boxes_b.goal(), mode, true);
  last_at_a_goal_ = clashing_piece(check, b, boxes_b, a_goal, boxes_a.goal(), mode, true);
}

// At offset d (intervals), show-time interval k holds piece k of a and piece k - d of b, from k = 0
// until both have arrived.
bool ShiftClashes::hovers_clash(long d) const {
  const long ca = a_.count(), cb = b_.count();
  return goals_clash_                                               // both arrived: reached at every shift
         || (first_at_b_start_ >= 0 && d > first_at_b_start_)       // a flies while b waits at its start
         || (a_goal_meets_b_start_ && d > ca)                       // a arrived while b waits at its start
         || (last_at_b_goal_ >= 0 && d + cb <= last_at_b_goal_)     // a flies after b arrived
         || (last_at_a_goal_ >= 0 && last_at_a_goal_ >= ca - d);    // b flies after a arrived
}

bool ShiftClashes::flights_clash(long d) const {
  const long ca = a_.count(), cb = b_.count(), block = TrackBoxes::kBlock;
  for (long ba = 0; ba < boxes_a_.blocks(); ++ba) {
    // Pieces ka of this block meet pieces kb = ka - d of b that are in flight.
    const long a_lo = std::max(ba * block, d), a_hi = std::min({(ba + 1) * block, ca, cb + d});
    if (a_lo >= a_hi) continue;
    for (long bb = (a_lo - d) / block; bb <= (a_hi - 1 - d) / block; ++bb) {
      if (!boxes_a_.block(ba).meets(boxes_b_.block(bb))) continue;
      const long lo = std::max(a_lo, bb * block + d), hi = std::min(a_hi, (bb + 1) * block + d);
      for (long ka = lo; ka < hi; ++ka)
        if (boxes_a_.piece(ka).meets(boxes_b_.piece(ka - d)) && check_.clash(a_.at(ka), b_.at(ka - d), mode_))
          return true;
    }
  }
  return false;
}

bool ShiftClashes::at(std::int64_t shift) const {
  const long d = static_cast<long>(shift) * check_.intervals_per_step();
  return hovers_clash(d) || flights_clash(d);
}

std::int64_t ShiftClashes::largest_below(std::int64_t top) const {
  for (std::int64_t m = top - 1; m >= 0; --m)
    if (at(m)) return m;
  return -1;
}

}  // namespace windres
