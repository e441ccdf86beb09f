#include "windres/schedule/formation.hpp"

#include <stdexcept>
#include <cmath>
#include <string>

#include "windres/grid/formation_footprints.hpp"
#include "windres/parallel.hpp"

namespace windres {

Formation::Formation(DroneProfile profile, const Points& starts, const Points& goals, GridSpec grid, int threads)
    : profile_(std::move(profile)), grid_(grid), threads_(threads) {
  if (starts.rows() != goals.rows())
    throw std::invalid_argument("formation: " + std::to_string(starts.rows()) + " starts but " +
                                std::to_string(goals.rows()) + " goals");
  motions_.reserve(starts.rows());
  for (Eigen::Index i = 0; i < starts.rows(); ++i) {
    if (!starts.row(i).allFinite() || !goals.row(i).allFinite())
      throw std::invalid_argument("formation: drone " + std::to_string(i) +
                                  " has a non-finite start or goal coordinate");
    motions_.emplace_back(starts.row(i).transpose(), goals.row(i).transpose(), profile_.limits());
  }
  footprints_ = compute_footprints(profile_, motions_, grid_, true, threads);
  sampled_.assign(motions_.size(), false);
  samples_.assign(motions_.size(), {});
  sample_dt_.assign(motions_.size(), 0.0);
  path_duration_.assign(motions_.size(), -1.0);
  paths_.assign(motions_.size(), std::nullopt);
}

std::vector<FlightShape> Formation::flights() const {
  std::vector<FlightShape> out(motions_.size());
  for (std::size_t i = 0; i < motions_.size(); ++i) {
    out[i].line = &motions_[i];
    if (paths_[i]) {
      out[i].path = &*paths_[i];
    } else if (sampled_[i]) {
      out[i].samples = &samples_[i];
      out[i].sample_dt = sample_dt_[i];
    }
  }
  return out;
}

void Formation::set_sampled_trajectory(int i, const std::vector<Eigen::Vector3d>& positions, double sample_dt) {
  if (i < 0 || i >= size()) throw std::invalid_argument("formation: no drone " + std::to_string(i));
  if (positions.size() < 2)
    throw std::invalid_argument("formation: drone " + std::to_string(i) + " needs at least 2 trajectory samples");
  footprints_[i] = compute_footprint_sampled(profile_, positions, sample_dt, grid_, true);
  changed(i);
  paths_[i].reset();
  sampled_[i] = true;
  samples_[i] = positions;
  sample_dt_[i] = sample_dt;
}

void Formation::set_path(int i, const WaypointPath& path, double sample_dt) {
  if (i < 0 || i >= size()) throw std::invalid_argument("formation: no drone " + std::to_string(i));
  if ((path.waypoints().front() - motions_[i].start()).norm() > 1e-9 ||
      (path.waypoints().back() - motions_[i].goal()).norm() > 1e-9)
    throw std::invalid_argument("formation: drone " + std::to_string(i) +
                                "'s path must start at its start and end at its goal");
  if (path.aligned_to(grid_.step())) {
    footprints_[i] = compute_footprint_path(profile_, path, grid_, true);
    changed(i);
    sampled_[i] = true;  // checked on its own track, like sampled flights
    samples_[i].clear();
    paths_[i] = path;
  } else {
    set_sampled_trajectory(i, path.samples(sample_dt), sample_dt);
  }
  path_duration_[i] = path.duration();
}

void Formation::chain(int first, int next) {
  if (first < 0 || next < 0 || first >= size() || next >= size() || first == next)
    throw std::invalid_argument("formation: chain needs two different drone indices in [0, " + std::to_string(size()) +
                                ")");
  if ((motions_[first].goal() - motions_[next].start()).norm() > 1e-9)
    throw std::invalid_argument("formation: drone " + std::to_string(next) + " must start where drone " +
                                std::to_string(first) + " ends");
  for (const auto& [a, b] : chains_)
    if (a == first || b == next)
      throw std::invalid_argument("formation: chains must form simple sequences (drone " + std::to_string(first) +
                                  " -> " + std::to_string(next) + ")");
  chains_.emplace_back(first, next);
}

void Formation::apply_chains(DelayMatrix& d) const {
  if (chains_.empty()) return;
  const std::vector<double> t = durations();
  std::vector<int> next(size(), -1), has_prev(size(), 0);
  for (const auto& [a, b] : chains_) next[a] = b, has_prev[b] = 1;
  for (int head = 0; head < size(); ++head) {
    if (has_prev[head] || next[head] < 0) continue;
    // One drone's legs: each leaves once the one before has arrived (later ones follow from that).
    std::vector<int> legs;
    for (int k = head; k >= 0 && legs.size() <= static_cast<std::size_t>(size()); k = next[k]) legs.push_back(k);
    for (std::size_t x = 0; x < legs.size(); ++x)
      for (std::size_t y = x + 1; y < legs.size(); ++y) {
        const std::int64_t after =
            y == x + 1 ? static_cast<std::int64_t>(std::ceil(t[legs[x]] / grid_.step() - 1e-9)) : 0;
        d.set(legs[x], legs[y], after);
        d.set(legs[y], legs[x], DelayMatrix::kNone);
      }
  }
  d.finalize();
}

double Formation::check_interval(double exact_interval) const {
  return ExactPairCheck(profile_, exact_interval, grid_.step()).interval();
}

void Formation::set_goal(int i, const Eigen::Vector3d& goal) {
  if (i < 0 || i >= size()) throw std::invalid_argument("formation: no drone " + std::to_string(i));
  if (!goal.allFinite())
    throw std::invalid_argument("formation: drone " + std::to_string(i) + " gets a non-finite goal");
  motions_[i] = StraightLineMotion(motions_[i].start(), goal, profile_.limits());
  footprints_[i] = compute_footprint(profile_, motions_[i], grid_, true);
  changed(i);
  sampled_[i] = false;
  samples_[i].clear();
  path_duration_[i] = -1.0;
  paths_[i].reset();
}

std::vector<double> Formation::durations() const {
  std::vector<double> d;
  d.reserve(motions_.size());
  for (std::size_t i = 0; i < motions_.size(); ++i)
    d.push_back(path_duration_[i] >= 0.0 ? path_duration_[i] : motions_[i].duration());
  return d;
}

std::optional<std::int64_t> Formation::brute_force_delay(int i, int j, Compatibility mode) const {
  if (i < 0 || j < 0 || i >= size() || j >= size() || i == j)
    throw std::invalid_argument("formation: brute_force_delay needs two different drone indices in [0, " +
                                std::to_string(size()) + ")");
  return windres::brute_force_delay(footprints_[i], footprints_[j], grid_, mode);
}

}  // namespace windres

namespace windres {

DelayMatrix Formation::delays(const PairModes& modes, double exact_interval) const {
  DelayMatrix d = pairwise_delays(footprints_, modes);
  bool refine = exact_interval > 0.0;
  for (std::size_t i = 0; refine && i < sampled_.size(); ++i)
    if (sampled_[i] && !paths_[i] && std::abs(sample_dt_[i] - check_interval(exact_interval)) > 1e-12)
      refine = false;  // sampled at another period than the exact check: keep the grid's delays
  if (refine) {
    const bool same = cache_ && cache_->interval == exact_interval && cache_->modes.base() == modes.base() &&
                      cache_->modes.relaxed() == modes.relaxed();
    const EarlierRefinement reuse =
        same ? EarlierRefinement{&cache_->grid, &cache_->refined, &cache_->changed} : EarlierRefinement{};
    DelayMatrix refined = refine_delays(d, flights(), profile_, grid_.step(), modes, exact_interval, threads_, reuse);
    cache_ = RefinementCache{modes, exact_interval, std::move(d), refined, std::vector<bool>(motions_.size(), false)};
    d = std::move(refined);
  }
  apply_chains(d);
  return d;
}

void Formation::changed(int i) {
  if (cache_) cache_->changed[i] = true;
}

ValidationReport Formation::validate(const std::vector<double>& start_times, Compatibility mode,
                                     double exact_interval) const {
  ValidationReport report = validate_footprints(footprints_, start_times, grid_, mode, threads_);
  if (exact_interval <= 0.0) return report;
  const ExactPairCheck check(profile_, exact_interval, grid_.step());
  const std::vector<FlightShape> shapes = flights();
  auto confirmed = [&](const Violation& v, Compatibility m) {
    if (sampled_[v.drone_a] || sampled_[v.drone_b]) {
      // Sampled flights are checked on whole intervals: only start times on the interval grid.
      const double h = check.interval();
      const long oa = std::lround(start_times[v.drone_a] / h), ob = std::lround(start_times[v.drone_b] / h);
      if (std::abs(oa * h - start_times[v.drone_a]) > 1e-9 || std::abs(ob * h - start_times[v.drone_b]) > 1e-9)
        return true;
      try {
        return check.first_clash(shapes[v.drone_a].track(profile_, h), oa, shapes[v.drone_b].track(profile_, h), ob,
                                 m) >= 0.0;
      } catch (const std::invalid_argument&) {
        return true;  // samples not at the check interval: the grid's verdict stands
      }
    }
    return check.first_clash(motions_[v.drone_a], start_times[v.drone_a], motions_[v.drone_b], start_times[v.drone_b],
                             m) >= 0.0;
  };
  // Each clash is confirmed on its own (both cores), then sorted out in the grid's order.
  const std::size_t clashes = report.violations.size();
  std::vector<char> real(clashes + report.wind_entries.size());
  parallel_for(real.size(), threads_, [&](std::size_t k) {
    real[k] = k < clashes ? confirmed(report.violations[k], mode)
                          : confirmed(report.wind_entries[k - clashes], Compatibility::Full);
  });
  std::vector<Violation> kept, kept_entries;
  for (std::size_t k = 0; k < clashes; ++k) (real[k] ? kept : report.unconfirmed).push_back(report.violations[k]);
  for (std::size_t k = clashes; k < real.size(); ++k)
    (real[k] ? kept_entries : report.unconfirmed).push_back(report.wind_entries[k - clashes]);
  report.violations = std::move(kept);
  report.wind_entries = std::move(kept_entries);
  report.valid = report.violations.empty();
  return report;
}

}  // namespace windres
