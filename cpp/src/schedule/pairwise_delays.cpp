#include "windres/schedule/pairwise_delays.hpp"

#include <algorithm>
#include <stdexcept>

#include "windres/grid/reservation_grid.hpp"

namespace windres {

std::int64_t DelayMatrix::at(int i, int j) const {
  if (!pending_[i].empty()) throw std::logic_error("DelayMatrix: read before finalize()");
  const auto& row = rows_[i];
  const auto it = std::lower_bound(row.begin(), row.end(), j, [](const Entry& e, int key) { return e.j < key; });
  return it != row.end() && it->j == j ? it->v : 0;
}

void DelayMatrix::compact(int i) {
  auto& row = rows_[i];
  auto& add = pending_[i];
  if (add.empty()) return;
  row.insert(row.end(), add.begin(), add.end());
  add.clear();
  add.shrink_to_fit();
  std::sort(row.begin(), row.end(), [](const Entry& a, const Entry& b) { return a.j != b.j ? a.j < b.j : a.v > b.v; });
  // Largest first within a column: keeping the first of each run keeps the maximum.
  row.erase(std::unique(row.begin(), row.end(), [](const Entry& a, const Entry& b) { return a.j == b.j; }), row.end());
}

void DelayMatrix::set(int i, int j, std::int64_t v) {
  compact(i);
  auto& row = rows_[i];
  const auto it = std::lower_bound(row.begin(), row.end(), j, [](const Entry& e, int key) { return e.j < key; });
  if (it != row.end() && it->j == j) it->v = v;
  else row.insert(it, Entry{j, v});
}

void DelayMatrix::finalize() {
  for (int i = 0; i < n_; ++i) {
    compact(i);
    auto& row = rows_[i];
    row.erase(std::remove_if(row.begin(), row.end(), [](const Entry& e) { return e.v == 0; }), row.end());
  }
  for (auto& v : neighbours_) v.clear();
  for (int i = 0; i < n_; ++i)
    for (const Entry& e : rows_[i]) {
      neighbours_[i].push_back(e.j);
      neighbours_[e.j].push_back(i);
    }
  for (int i = 0; i < n_; ++i) {
    auto& nb = neighbours_[i];
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    incoming_[i].clear();
    incoming_[i].reserve(nb.size());
    for (int j : nb) incoming_[i].push_back(Partner{j, at(j, i)});
  }
}

std::size_t DelayMatrix::constrained_pairs() const {
  std::size_t c = 0;
  for (const auto& v : neighbours_) c += v.size();
  return c / 2;
}

namespace {

// One drone's presence in one cell for one buffer kind: the earliest and latest step over its runs.
struct CellPresence {
  PackedCell cell;
  std::int32_t drone;
  BufferKind kind;
  std::int64_t first;
  std::int64_t last;
};

void collect(const std::vector<StepRun>& runs, int drone, BufferKind kind, std::vector<CellPresence>& out) {
  for (std::size_t r = 0; r < runs.size();) {
    CellPresence p{runs[r].cell, drone, kind, runs[r].first, runs[r].last};
    for (++r; r < runs.size() && runs[r].cell == p.cell; ++r) {
      p.first = std::min<std::int64_t>(p.first, runs[r].first);
      p.last = std::max<std::int64_t>(p.last, runs[r].last);
    }
    out.push_back(p);
  }
}

// Largest clashing shift of j relative to i in a shared cell, plus one.
std::int64_t delay_from(const CellPresence& i, const CellPresence& j) {
  if (i.last == StepRun::kAfterArrival || j.first == StepRun::kBeforeStart) return DelayMatrix::kNone;
  return i.last - j.first + 1;
}

}  // namespace

DelayMatrix pairwise_delays(const std::vector<Footprint>& footprints, const PairModes& modes) {
  const Compatibility mode = modes.base();
  const bool uniform = modes.uniform();
  const int n = static_cast<int>(footprints.size());
  DelayMatrix d(n);
  std::vector<CellPresence> index;
  std::size_t total = 0;
  for (const auto& f : footprints) total += f.safety.size() + (mode == Compatibility::Full ? f.wind.size() : 0);
  index.reserve(total);
  for (int i = 0; i < n; ++i) {
    collect(footprints[i].safety, i, BufferKind::Safety, index);
    if (mode == Compatibility::Full) collect(footprints[i].wind, i, BufferKind::Wind, index);
  }
  std::sort(index.begin(), index.end(), [](const CellPresence& a, const CellPresence& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.drone < b.drone;
  });
  for (std::size_t g = 0; g < index.size();) {
    std::size_t e = g + 1;
    while (e < index.size() && index[e].cell == index[g].cell) ++e;
    for (std::size_t a = g; a < e; ++a) {
      for (std::size_t b = a + 1; b < e; ++b) {
        const CellPresence& p = index[a];
        const CellPresence& q = index[b];
        if (p.drone == q.drone || !kinds_clash(p.kind, q.kind, uniform ? mode : modes.of(p.drone, q.drone))) continue;
        d.raise(p.drone, q.drone, delay_from(p, q));
        d.raise(q.drone, p.drone, delay_from(q, p));
      }
    }
    g = e;
  }
  d.finalize();
  return d;
}

namespace {

// Reserve every tile of a footprint, shifted by `offset` steps, within global steps [0, horizon].
bool reserve_tiles(ReservationGrid& grid, const Footprint& f, int drone, std::int64_t offset, std::int64_t horizon,
                   Compatibility mode) {
  bool ok = true;
  for (BufferKind kind : {BufferKind::Safety, BufferKind::Wind}) {
    if (kind == BufferKind::Wind && mode == Compatibility::Partial) continue;  // records never block
    for (const StepRun& run : f.runs(kind)) {
      const std::int64_t first = run.first == StepRun::kBeforeStart ? 0 : std::max<std::int64_t>(0, run.first + offset);
      const std::int64_t last = run.last == StepRun::kAfterArrival ? horizon : std::min(horizon, run.last + offset);
      const octomap::OcTreeKey key = unpack(run.cell);
      for (std::int64_t s = first; s <= last; ++s)
        if (grid.reserve_tile(key, s, drone, reservation_kind(kind, mode)).status == ReservationStatus::Conflict)
          ok = false;
    }
  }
  return ok;
}

}  // namespace

std::optional<std::int64_t> brute_force_delay(const Footprint& fi, const Footprint& fj, const GridSpec& grid,
                                              Compatibility mode) {
  // At a delay of flight_steps_i + 1 or more, i is parked at its goal before j leaves, and nothing
  // changes with a larger delay: that delay decides existence.
  std::int64_t last_clash = -1;
  for (std::int64_t m = 0; m <= fi.flight_steps + 1; ++m) {
    const std::int64_t horizon = std::max(fi.flight_steps, m + fj.flight_steps) + 1;
    ReservationGrid tiles(grid);
    reserve_tiles(tiles, fi, 0, 0, horizon, mode);
    if (!reserve_tiles(tiles, fj, 1, m, horizon, mode)) last_clash = m;
  }
  if (last_clash == fi.flight_steps + 1) return std::nullopt;
  return last_clash + 1;
}

}  // namespace windres
