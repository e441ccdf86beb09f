#include "windres/schedule/exact_compatibility.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "windres/grid/formation_footprints.hpp"
#include "windres/parallel.hpp"
#include "windres/schedule/shift_clashes.hpp"

namespace windres {

namespace {

IntervalTrack::Piece piece_over(const DroneProfile& profile, const StraightLineMotion& m, double l0, double l1) {
  const double v_max = m.profile().max_speed_in(l0, l1);
  const Eigen::Vector3d& u = m.direction();
  const double elevation = std::asin(std::clamp(u.z(), -1.0, 1.0));
  return IntervalTrack::Piece{m.start() + u * m.along(l0),
                              m.start() + u * (m.along(l1) + profile.stopping_distance(v_max, elevation)),
                              profile.wind_scale(v_max)};
}

// The box of a segment swept by a vertical solid of radius r spanning [z_lo, z_hi] (relative heights).
Box segment_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, double z_lo, double z_hi) {
  Box box{a.cwiseMin(b), a.cwiseMax(b)};
  box.low.x() -= r;
  box.low.y() -= r;
  box.high.x() += r;
  box.high.y() += r;
  box.low.z() += z_lo;
  box.high.z() += z_hi;
  return box;
}

}  // namespace

IntervalTrack::IntervalTrack(const DroneProfile& profile, const StraightLineMotion& m, double interval) {
  const double T = m.duration();
  const long n = T > 0.0 ? static_cast<long>(std::ceil(T / interval - 1e-9)) : 0;
  flight_.reserve(n);
  for (long k = 0; k < n; ++k) flight_.push_back(piece_over(profile, m, k * interval, std::min((k + 1) * interval, T)));
  start_ = Piece{m.start(), m.start(), profile.wind_scale(0.0)};
  goal_ = Piece{m.goal(), m.goal(), profile.wind_scale(0.0)};
}

IntervalTrack::IntervalTrack(const DroneProfile& profile, const std::vector<Eigen::Vector3d>& positions,
                             double sample_dt, double interval) {
  if (positions.size() < 2 || !(sample_dt > 0.0))
    throw std::invalid_argument("interval track: need >= 2 samples and sample_dt > 0");
  const double T = (positions.size() - 1) * sample_dt;
  auto at = [&](double t) {  // linear interpolation of the samples
    const double u = std::clamp(t / sample_dt, 0.0, static_cast<double>(positions.size() - 1));
    const std::size_t j = std::min(static_cast<std::size_t>(u), positions.size() - 2);
    return Eigen::Vector3d(positions[j] + (positions[j + 1] - positions[j]) * (u - j));
  };
  const long n = static_cast<long>(std::ceil(T / interval - 1e-9));
  const bool aligned = std::abs(interval - sample_dt) < 1e-12;
  for (long k = 0; k < n; ++k) {
    const double l0 = k * interval, l1 = std::min((k + 1) * interval, T);
    // Resampling at another interval would cut corners of the polyline: only aligned samples.
    if (!aligned) throw std::invalid_argument("interval track: sampled flights must be sampled at the check interval");
    const Eigen::Vector3d a = at(l0), b = at(l1);
    const Eigen::Vector3d v = (b - a) / std::max(l1 - l0, 1e-12);
    const double speed = v.norm();
    flight_.push_back(Piece{a, speed > 0.0 ? Eigen::Vector3d(b + v / speed * profile.stopping_distance(v)) : b,
                            profile.wind_scale(speed)});
  }
  start_ = Piece{positions.front(), positions.front(), profile.wind_scale(0.0)};
  goal_ = Piece{positions.back(), positions.back(), profile.wind_scale(0.0)};
}

IntervalTrack::IntervalTrack(const DroneProfile& profile, const WaypointPath& path, double interval) {
  if (!path.aligned_to(interval))
    throw std::invalid_argument("interval track: path segments must leave on the interval grid");
  const auto& segments = path.segments();
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const long leave = std::lround(path.segment_start(k) / interval);
    const Eigen::Vector3d& w = path.waypoints()[k];
    while (static_cast<long>(flight_.size()) < leave) flight_.push_back(Piece{w, w, profile.wind_scale(0.0)});
    const IntervalTrack part(profile, segments[k], interval);
    for (long i = 0; i < part.count(); ++i) flight_.push_back(part.at(i));
  }
  start_ = Piece{path.waypoints().front(), path.waypoints().front(), profile.wind_scale(0.0)};
  goal_ = Piece{path.waypoints().back(), path.waypoints().back(), profile.wind_scale(0.0)};
}

IntervalTrack FlightShape::track(const DroneProfile& profile, double interval) const {
  if (samples) return IntervalTrack(profile, *samples, sample_dt, interval);
  if (path) return IntervalTrack(profile, *path, interval);
  return IntervalTrack(profile, *line, interval);
}

ExactPairCheck::ExactPairCheck(const DroneProfile& profile, double interval, double step) : profile_(profile) {
  if (!(interval > 0.0) || !std::isfinite(interval) || !(step > 0.0))
    throw std::invalid_argument("exact check: interval must be positive");
  per_step_ = std::max<long>(1, static_cast<long>(std::ceil(step / interval - 1e-9)));
  interval_ = step / per_step_;
  // Radii get a 1 % margin: more than the polygon excess of the FCL polytopes the continuous
  // validator uses (1/cos(pi/32) - 1 = 0.5 %), so a graze this check accepts never fails there.
  wind_slabs_ = profile.hover_wind_shape().circumscribing_cylinders(0.02);
  for (Frustum& f : wind_slabs_) f.r_bottom = f.r_top = f.r_top * kRadialMargin;
  safety_ = profile.safety_shape().parts()[0];
  safety_.r_bottom = safety_.r_top = safety_.r_top * kRadialMargin;
}

bool ExactPairCheck::wind_touches(const IntervalTrack::Piece& w, const IntervalTrack::Piece& s) const {
  if (!wind_box(w).meets(safety_box(s))) return false;
  const double k = w.wind_scale;
  const SweptFrustum sf{safety_, s.a, s.b};
  for (const Frustum& slab : wind_slabs_) {
    const Frustum scaled{slab.z_bottom * k, slab.z_top * k, slab.r_bottom * k, slab.r_top * k};
    if (swept_cylinders_overlap(SweptFrustum{scaled, w.a, w.b}, sf)) return true;
  }
  return false;
}

bool ExactPairCheck::clash(const IntervalTrack::Piece& x, const IntervalTrack::Piece& y, Compatibility mode) const {
  if (safety_box(x).meets(safety_box(y)) &&
      swept_cylinders_overlap(SweptFrustum{safety_, x.a, x.b}, SweptFrustum{safety_, y.a, y.b}))
    return true;
  return mode == Compatibility::Full && (wind_touches(x, y) || wind_touches(y, x));
}

Box ExactPairCheck::safety_box(const IntervalTrack::Piece& p) const {
  return segment_box(p.a, p.b, safety_.r_top, safety_.z_bottom, safety_.z_top);
}

Box ExactPairCheck::wind_box(const IntervalTrack::Piece& p) const {
  const VerticalSolid& hover = profile_.hover_wind_shape();
  const double k = p.wind_scale;
  return segment_box(p.a, p.b, hover.max_radius() * k * kRadialMargin, hover.z_min() * k, hover.z_max() * k);
}

bool ExactPairCheck::clash_at_shift(const IntervalTrack& a, const IntervalTrack& b, std::int64_t shift,
                                    Compatibility mode) const {
  return first_clash(a, 0, b, static_cast<long>(shift) * per_step_, mode) >= 0.0;
}

double ExactPairCheck::first_clash(const IntervalTrack& a, long offset_a, const IntervalTrack& b, long offset_b,
                                   Compatibility mode) const {
  // One interval after both have arrived decides the rest: nothing moves any more.
  const long end = std::max(offset_a + a.count(), offset_b + b.count()) + 1;
  for (long k = 0; k <= end; ++k)
    if (clash(a.at(k - offset_a), b.at(k - offset_b), mode)) return k * interval_;
  return -1.0;
}

double ExactPairCheck::first_clash(const StraightLineMotion& a, double start_a, const StraightLineMotion& b,
                                   double start_b, Compatibility mode) const {
  const double end = std::max(start_a + a.duration(), start_b + b.duration()) + interval_;
  const long n = static_cast<long>(std::ceil(end / interval_));
  auto over = [&](const StraightLineMotion& m, double start, double t0, double t1) {
    const double T = m.duration();
    return piece_over(profile_, m, std::clamp(t0 - start, 0.0, T), std::clamp(t1 - start, 0.0, T));
  };
  // Blocks of intervals are tested through the boxes of their whole pieces first: a piece over a
  // block holds every interval's segment, stopping distance and (between its wind scales at rest
  // and at the block's top speed) wind box, so boxes that do not meet clear the whole block.
  constexpr long kBlock = 64;
  auto wind_hull = [&](IntervalTrack::Piece p) {
    Box box = wind_box(p);
    p.wind_scale = profile_.wind_scale(0.0);
    box.cover(wind_box(p));
    return box;
  };
  auto block_may_clash = [&](double t0, double t1) {
    const IntervalTrack::Piece x = over(a, start_a, t0, t1), y = over(b, start_b, t0, t1);
    if (safety_box(x).meets(safety_box(y))) return true;
    return mode == Compatibility::Full && (wind_hull(x).meets(safety_box(y)) || wind_hull(y).meets(safety_box(x)));
  };
  for (long k = 0; k <= n; ++k) {
    const double t0 = k * interval_, t1 = (k + 1) * interval_;
    if (k % kBlock == 0 && !block_may_clash(t0, (k + kBlock) * interval_)) {
      k += kBlock - 1;
      continue;
    }
    if (clash(over(a, start_a, t0, t1), over(b, start_b, t0, t1), mode)) return t0;
    // While neither drone moves, every interval has the same two pieces: skip to just before the
    // next start (the one test above stands for them all; never moving again: no clash ever).
    const bool a_waits = t1 <= start_a, b_waits = t1 <= start_b;
    if ((a_waits || t0 >= start_a + a.duration()) && (b_waits || t0 >= start_b + b.duration())) {
      if (!a_waits && !b_waits) return -1.0;
      const double next = std::min(a_waits ? start_a : end, b_waits ? start_b : end);
      k = std::max(k, static_cast<long>(std::floor(next / interval_)) - 2);
    }
  }
  return -1.0;
}

std::int64_t refine_pair_delay(const ExactPairCheck& check, const IntervalTrack& ti, const TrackBoxes& bi,
                               const IntervalTrack& tj, const TrackBoxes& bj, std::int64_t grid_delay, double step,
                               Compatibility mode) {
  // Once i has parked, a later start of j changes nothing: that shift decides existence.
  const ShiftClashes clashes(check, ti, bi, tj, bj, mode);
  std::int64_t top = grid_delay;
  if (top == DelayMatrix::kNone) {
    top = static_cast<std::int64_t>(std::ceil(ti.count() * check.interval() / step)) + 1;
    if (clashes.at(top)) return DelayMatrix::kNone;
  }
  return clashes.largest_below(top) + 1;
}

namespace {

// The exact check's tracks of the drones, built when a pair first needs them and freed after the
// last pair that does: pairs are refined in the order of their lower drone, so only the drones
// whose pairs span the current one are held (a fifth of a 5,000-drone show instead of all of it;
// each track holds an interval's segment and boxes, about 100 bytes per 0.02 s of flight).
class LiveTracks {
 public:
  LiveTracks(const std::vector<FlightShape>& flights, const DroneProfile& profile, const ExactPairCheck& check,
             const std::vector<char>& needs_wind, int threads)
      : flights_(flights),
        profile_(profile),
        check_(check),
        needs_wind_(needs_wind),
        threads_(threads),
        tracks_(flights.size()),
        safety_(flights.size()),
        wind_(flights.size()) {}
  void build(const std::vector<int>& drones) {
    std::vector<int> missing;
    for (int d : drones)
      if (!tracks_[d]) missing.push_back(d);
    parallel_for(missing.size(), threads_, [&](std::size_t k) {
      const int d = missing[k];
      tracks_[d] = std::make_unique<IntervalTrack>(flights_[d].track(profile_, check_.interval()));
      safety_[d] = std::make_unique<TrackBoxes>(check_, *tracks_[d], Compatibility::Partial);
      if (needs_wind_[d]) wind_[d] = std::make_unique<TrackBoxes>(check_, *tracks_[d], Compatibility::Full);
    });
  }
  void release(int d) { tracks_[d].reset(), safety_[d].reset(), wind_[d].reset(); }
  const IntervalTrack& track(int d) const { return *tracks_[d]; }
  const TrackBoxes& boxes(int d, Compatibility mode) const {
    return mode == Compatibility::Full ? *wind_[d] : *safety_[d];
  }

 private:
  const std::vector<FlightShape>& flights_;
  const DroneProfile& profile_;
  const ExactPairCheck& check_;
  const std::vector<char>& needs_wind_;
  int threads_;
  std::vector<std::unique_ptr<IntervalTrack>> tracks_;
  std::vector<std::unique_ptr<TrackBoxes>> safety_, wind_;
};

constexpr std::size_t kPairsPerRound = 4096;  // pairs refined together (in parallel) between builds and releases

}  // namespace

DelayMatrix refine_delays(const DelayMatrix& grid, const std::vector<FlightShape>& flights, const DroneProfile& profile,
                          double step, const PairModes& modes, double interval, int threads,
                          const EarlierRefinement& reuse) {
  const int n = grid.size();
  if (static_cast<int>(flights.size()) != n) throw std::invalid_argument("refine_delays: one flight per drone needed");
  const ExactPairCheck check(profile, interval, step);
  std::vector<std::pair<int, int>> pairs;
  DelayMatrix out = grid;
  const bool can_reuse = reuse.grid && reuse.refined && reuse.changed && reuse.grid->size() == n;
  for (int i = 0; i < n; ++i)
    for (int j : grid.neighbours(i))
      if (grid.at(i, j) != 0) {
        if (can_reuse && !(*reuse.changed)[i] && !(*reuse.changed)[j] && reuse.grid->at(i, j) == grid.at(i, j)) {
          out.set(i, j, reuse.refined->at(i, j));
          continue;
        }
        pairs.emplace_back(i, j);
      }
  // Broad-phase boxes per mode: safety only for partial pairs, safety and wind for full ones.
  std::vector<char> needs_wind(n, 0);
  std::vector<std::size_t> last_use(n, 0);
  std::stable_sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) {
    return std::min(x.first, x.second) < std::min(y.first, y.second);
  });
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [i, j] = pairs[k];
    if (modes.of(i, j) == Compatibility::Full) needs_wind[i] = needs_wind[j] = 1;
    last_use[i] = last_use[j] = k;
  }
  LiveTracks live(flights, profile, check, needs_wind, threads);
  std::vector<std::int64_t> refined(pairs.size());
  std::vector<int> drones;
  for (std::size_t begin = 0; begin < pairs.size(); begin += kPairsPerRound) {
    const std::size_t end = std::min(pairs.size(), begin + kPairsPerRound);
    drones.clear();
    for (std::size_t k = begin; k < end; ++k) drones.push_back(pairs[k].first), drones.push_back(pairs[k].second);
    std::sort(drones.begin(), drones.end());
    drones.erase(std::unique(drones.begin(), drones.end()), drones.end());
    live.build(drones);
    parallel_for(end - begin, threads, [&](std::size_t k) {
      const auto [i, j] = pairs[begin + k];
      const Compatibility mode = modes.of(i, j);
      refined[begin + k] = refine_pair_delay(check, live.track(i), live.boxes(i, mode), live.track(j),
                                             live.boxes(j, mode), grid.at(i, j), step, mode);
    });
    for (int d : drones)
      if (last_use[d] < end) live.release(d);
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) out.set(pairs[k].first, pairs[k].second, refined[k]);
  out.finalize();
  return out;
}

}  // namespace windres
