// validate_footprints by sorting and sweeping: the same report as the reservation grid
// (validate_footprints_reference), without a grid of every cell. The cells are cut into slices of
// about kSliceRuns runs (footprints are sorted by cell, so a drone's runs of a slice are one range
// of its vectors); each slice gathers its runs in global steps, sorts them by cell and first step,
// and pairs the runs of a cell that overlap in time. Slices are checked in parallel.
#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "windres/grid/plan_validation.hpp"
#include "windres/parallel.hpp"

namespace windres {

namespace {

constexpr std::size_t kSliceRuns = std::size_t{1} << 20;  // by default: about 24 MB of runs per slice and thread
constexpr std::size_t kSamplesPerSlice = 64;

// One reserved run in global steps.
struct Tile {
  PackedCell cell;
  std::int32_t first;
  std::int32_t last;
  std::int32_t drone;
  BufferKind kind;
};

// A pair's clash as the grid would find it first: the earliest step; at equal steps the clash the
// grid meets first, i.e. found by the later drone's safety runs before its wind runs, then in cell order.
struct Clash {
  std::int64_t step;
  BufferKind later_kind;
  PackedCell cell;
  bool before(const Clash& o) const {
    return std::tie(step, later_kind, cell) < std::tie(o.step, o.later_kind, o.cell);
  }
};

using PairKey = std::tuple<int, int, bool>;  // (entering drone, other drone, wind)

struct PairKeyHash {
  std::size_t operator()(const PairKey& k) const {
    const auto [a, b, wind] = k;
    return std::hash<std::uint64_t>()((static_cast<std::uint64_t>(a) << 33) ^ (static_cast<std::uint64_t>(b) << 1) ^
                                      static_cast<std::uint64_t>(wind));
  }
};

struct SliceResult {
  std::unordered_map<PairKey, Clash, PairKeyHash> clashes;
  std::size_t reservations = 0;
  std::size_t cells = 0;
};

void check_sorted(const std::vector<StepRun>& runs) {
  for (std::size_t r = 1; r < runs.size(); ++r)
    if (runs[r].cell < runs[r - 1].cell) throw std::logic_error("validate: footprint runs are not sorted by cell");
}

// Cell values at which slices begin (the first slice begins at cell 0), from a sample of the runs.
std::vector<PackedCell> slice_bounds(const std::vector<Footprint>& footprints, std::size_t slice_runs) {
  std::size_t total = 0;
  for (const auto& f : footprints) total += f.safety.size() + f.wind.size();
  const std::size_t slices = std::max<std::size_t>(1, (total + slice_runs - 1) / slice_runs);
  if (slices == 1) return {0};
  const std::size_t every = std::max<std::size_t>(1, total / (slices * kSamplesPerSlice));
  std::vector<PackedCell> sample;
  for (const auto& f : footprints)
    for (BufferKind kind : {BufferKind::Safety, BufferKind::Wind})
      for (std::size_t r = 0; r < f.runs(kind).size(); r += every) sample.push_back(f.runs(kind)[r].cell);
  std::sort(sample.begin(), sample.end());
  std::vector<PackedCell> bounds{0};
  for (std::size_t s = 1; s < slices; ++s) {
    const PackedCell b = sample[s * sample.size() / slices];
    if (b > bounds.back()) bounds.push_back(b);
  }
  return bounds;
}

std::pair<std::size_t, std::size_t> runs_in(const std::vector<StepRun>& runs, PackedCell lo, PackedCell hi, bool last) {
  auto below = [](const StepRun& r, PackedCell c) { return r.cell < c; };
  const auto b = std::lower_bound(runs.begin(), runs.end(), lo, below);
  const auto e = last ? runs.end() : std::lower_bound(b, runs.end(), hi, below);
  return {static_cast<std::size_t>(b - runs.begin()), static_cast<std::size_t>(e - runs.begin())};
}

// Pairs the overlapping runs of one cell (tiles [b, e), sorted by first step).
void sweep_cell(const std::vector<Tile>& tiles, std::size_t b, std::size_t e, SliceResult& out) {
  for (std::size_t i = b; i < e; ++i) {
    for (std::size_t j = i + 1; j < e && tiles[j].first <= tiles[i].last; ++j) {
      const Tile& p = tiles[i];
      const Tile& q = tiles[j];
      if (p.drone == q.drone || (p.kind == BufferKind::Wind && q.kind == BufferKind::Wind)) continue;
      const bool wind = p.kind == BufferKind::Wind || q.kind == BufferKind::Wind;
      const Tile& later = p.drone > q.drone ? p : q;
      const Tile& earlier = p.drone > q.drone ? q : p;
      // Safety vs safety: (lower, higher) index; safety in wind: (the safety buffer's drone, the wind's).
      const int entering = wind ? (p.kind == BufferKind::Safety ? p.drone : q.drone) : earlier.drone;
      const int other = wind ? (p.kind == BufferKind::Safety ? q.drone : p.drone) : later.drone;
      const Clash c{std::max(p.first, q.first), later.kind, p.cell};
      auto [it, inserted] = out.clashes.try_emplace(PairKey{entering, other, wind}, c);
      if (!inserted && c.before(it->second)) it->second = c;
    }
  }
}

SliceResult check_slice(const std::vector<Footprint>& footprints, const std::vector<double>& start_times,
                        const GridSpec& grid, std::int64_t horizon, PackedCell lo, PackedCell hi, bool last_slice) {
  std::vector<Tile> tiles;
  for (std::size_t d = 0; d < footprints.size(); ++d) {
    // A start time between steps makes a local step touch two global steps: widen conservatively.
    const std::int64_t lo_step = grid.step_floor(start_times[d]), hi_step = grid.step_ceil(start_times[d]);
    for (BufferKind kind : {BufferKind::Safety, BufferKind::Wind}) {
      const auto& runs = footprints[d].runs(kind);
      const auto [b, e] = runs_in(runs, lo, hi, last_slice);
      for (std::size_t r = b; r < e; ++r) {
        const StepRun& run = runs[r];
        const std::int64_t first =
            run.first == StepRun::kBeforeStart ? 0 : std::max<std::int64_t>(0, run.first + lo_step);
        const std::int64_t last = run.last == StepRun::kAfterArrival ? horizon : std::min(horizon, run.last + hi_step);
        if (last < first) continue;
        tiles.push_back(Tile{run.cell, static_cast<std::int32_t>(first), static_cast<std::int32_t>(last),
                             static_cast<std::int32_t>(d), kind});
      }
    }
  }
  std::sort(tiles.begin(), tiles.end(), [](const Tile& a, const Tile& b) {
    return std::tie(a.cell, a.first, a.drone, a.kind) < std::tie(b.cell, b.first, b.drone, b.kind);
  });
  SliceResult out;
  out.reservations = tiles.size();
  for (std::size_t g = 0; g < tiles.size();) {
    std::size_t e = g + 1;
    while (e < tiles.size() && tiles[e].cell == tiles[g].cell) ++e;
    sweep_cell(tiles, g, e, out);
    ++out.cells;
    g = e;
  }
  return out;
}

}  // namespace

ValidationReport validate_footprints(const std::vector<Footprint>& footprints, const std::vector<double>& start_times,
                                     const GridSpec& grid, Compatibility mode, int threads, std::size_t slice_runs) {
  const std::int64_t horizon = validation_horizon(footprints, start_times, grid);
  if (horizon >= std::numeric_limits<std::int32_t>::max())
    throw std::invalid_argument("validate: the plan lasts more steps than the grid can count");
  for (const auto& f : footprints) check_sorted(f.safety), check_sorted(f.wind);
  const std::vector<PackedCell> bounds = slice_bounds(footprints, slice_runs > 0 ? slice_runs : kSliceRuns);
  std::vector<SliceResult> slices(bounds.size());
  parallel_for(bounds.size(), threads, [&](std::size_t s) {
    const bool last = s + 1 == bounds.size();
    slices[s] = check_slice(footprints, start_times, grid, horizon, bounds[s], last ? 0 : bounds[s + 1], last);
  });
  // In the reference's order: pairs by key, each its earliest clash (a cell lies in one slice only,
  // but a pair can clash in several slices).
  std::map<PairKey, Clash> first;
  ValidationReport report;
  report.mode = mode;
  for (SliceResult& s : slices) {
    report.reservations += s.reservations;
    report.cells += s.cells;
    for (const auto& [key, c] : s.clashes) {
      auto [it, inserted] = first.try_emplace(key, c);
      if (!inserted && c.before(it->second)) it->second = c;
    }
    s.clashes = {};
  }
  for (const auto& [key, c] : first) {
    const auto [entering, other, wind] = key;
    add_clash(report, Violation{entering, other, c.step * grid.step(), grid.cell_center(unpack(c.cell)), wind});
  }
  finish_report(report);
  return report;
}

}  // namespace windres
