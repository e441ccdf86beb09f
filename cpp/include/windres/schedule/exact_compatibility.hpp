#pragma once
// Exact pairwise compatibility, to remove the reservation grid's false positives (paper Sec. V,
// footnote 3: two buffers touching the same tile need not overlap). Time is cut into short
// intervals; over each, a straight-line flight's buffer is contained in its shape (scaled for the
// interval's top speed) swept from the interval's first position to its last position plus the
// largest stopping distance, so testing those swept shapes is conservative in continuous time and
// tight as the interval shrinks. Wind shapes are covered by thin circumscribing cylinders so every
// test is the analytic swept-cylinder test (FCL is kept for the continuous validator). The grid
// stays the broad phase: only pairs it constrains are refined.
#include <vector>

#include "windres/geometry/box.hpp"
#include "windres/geometry/buffer_geometry.hpp"
#include "windres/grid/compatibility.hpp"
#include "windres/motion/straight_line_motion.hpp"
#include "windres/motion/waypoint_path.hpp"
#include "windres/schedule/pairwise_delays.hpp"

namespace windres {

// A drone's buffers over consecutive intervals of its own flight time: index -1 is the hover
// before the start, [0, count) the flight, `count` the hover at the goal.
class IntervalTrack {
 public:
  struct Piece {
    Eigen::Vector3d a, b;  // swept segment
    double wind_scale;     // wind shape scale factor for the interval's top speed
  };
  IntervalTrack(const DroneProfile& profile, const StraightLineMotion& m, double interval);
  // A sampled flight (positions every sample_dt from its start, linear between samples),
  // resampled at the interval; each piece is one linear segment plus its stopping distance.
  IntervalTrack(const DroneProfile& profile, const std::vector<Eigen::Vector3d>& positions, double sample_dt,
                double interval);
  // A detour whose segments all leave on the interval grid: its segments' pieces in turn, the
  // drone hovering at each waypoint in between.
  IntervalTrack(const DroneProfile& profile, const WaypointPath& path, double interval);
  long count() const { return static_cast<long>(flight_.size()); }
  const Piece& at(long k) const { return k < 0 ? start_ : (k >= count() ? goal_ : flight_[k]); }

 private:
  std::vector<Piece> flight_;
  Piece start_, goal_;
};

class ExactPairCheck {
 public:
  // `interval` is rounded down so that it divides the grid step (shifts stay whole intervals).
  ExactPairCheck(const DroneProfile& profile, double interval, double step);

  double interval() const { return interval_; }
  long intervals_per_step() const { return per_step_; }

  // Do the buffers of two pieces clash (safety vs safety, and safety vs wind in full mode)?
  bool clash(const IntervalTrack::Piece& x, const IntervalTrack::Piece& y, Compatibility mode) const;
  // Boxes of a piece's buffers as `clash` bounds them: where the boxes of two pieces do not meet,
  // the pieces do not clash.
  Box safety_box(const IntervalTrack::Piece& p) const;
  Box wind_box(const IntervalTrack::Piece& p) const;
  // Does drone b starting `shift` grid steps after drone a ever clash with it?
  bool clash_at_shift(const IntervalTrack& a, const IntervalTrack& b, std::int64_t shift, Compatibility mode) const;
  // Tracks started `offset_a` and `offset_b` intervals after show time 0: first clash time or < 0.
  double first_clash(const IntervalTrack& a, long offset_a, const IntervalTrack& b, long offset_b,
                     Compatibility mode) const;
  // First clash time of two flights with arbitrary start times (s), or a negative value.
  double first_clash(const StraightLineMotion& a, double start_a, const StraightLineMotion& b, double start_b,
                     Compatibility mode) const;

 private:
  bool wind_touches(const IntervalTrack::Piece& wind_owner, const IntervalTrack::Piece& safety_owner) const;
  static constexpr double kRadialMargin = 1.01;
  const DroneProfile& profile_;
  double interval_;
  long per_step_;
  Frustum safety_;                   // the safety cylinder with the margin
  std::vector<Frustum> wind_slabs_;  // hover wind shape as thin circumscribing cylinders, with the margin
};

// Refine grid delays with the exact check: delta_exact = 1 + the largest clashing shift below the
// grid's delta (the grid is conservative, so no clash exists at or above it). Pairs the grid does
// not constrain are kept as they are.
// A drone's flight for the exact check: its straight line, its detour, or sampled positions when
// it is reserved along a predicted trajectory.
struct FlightShape {
  const StraightLineMotion* line = nullptr;
  const WaypointPath* path = nullptr;
  const std::vector<Eigen::Vector3d>* samples = nullptr;
  double sample_dt = 0.0;
  IntervalTrack track(const DroneProfile& profile, double interval) const;
};

class TrackBoxes;

// One pair's refined delay (drone j after drone i, in grid steps) from its grid delay; the boxes
// are the tracks' broad phase for the pair's mode (shift_clashes.hpp).
std::int64_t refine_pair_delay(const ExactPairCheck& check, const IntervalTrack& ti, const TrackBoxes& bi,
                               const IntervalTrack& tj, const TrackBoxes& bj, std::int64_t grid_delay, double step,
                               Compatibility mode);

// `reuse`: an earlier refinement of the same drones with the same modes and interval; pairs whose
// drones have not changed since (`changed`) and whose grid delay is the same keep its value.
struct EarlierRefinement {
  const DelayMatrix* grid = nullptr;
  const DelayMatrix* refined = nullptr;
  const std::vector<bool>* changed = nullptr;
};

DelayMatrix refine_delays(const DelayMatrix& grid_delays, const std::vector<FlightShape>& flights,
                          const DroneProfile& profile, double step, const PairModes& modes, double interval,
                          int threads = 0, const EarlierRefinement& reuse = {});

}  // namespace windres
