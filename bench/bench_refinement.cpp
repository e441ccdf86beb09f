// Exact refinement of the grid's pairwise delays: scanning both whole flights at every shift below
// the grid delay (the earlier method) vs testing only the piece pairs whose boxes meet
// (shift_clashes.hpp). Workload: a show transition from a 1 m ground grid to a sphere of about 1 m
// spacing, full compatibility (wind buffers make long delays), 0.2 m / 0.2 s grid, 0.02 s intervals.
// Prints seconds per method, the ratio, and whether every refined delay is equal. One thread.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "windres/schedule/formation.hpp"
#include "windres/schedule/shift_clashes.hpp"
#include "../tests/cpp/test_support.hpp"

using namespace windres;

namespace {

Formation::Points ground_grid(int n) {
  const int cols = static_cast<int>(std::ceil(std::sqrt(n)));
  Formation::Points p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << i % cols, i / cols, 0.0;
  return p;
}

// Fibonacci sphere above the grid's centre, radius chosen for about 1 m between neighbours.
Formation::Points sphere(int n, const Eigen::Vector3d& centre) {
  const double r = 1.05 * std::sqrt(n / (4.0 * M_PI));
  Formation::Points p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double phi = std::acos(1.0 - 2.0 * (i + 0.5) / n), th = M_PI * (1.0 + std::sqrt(5.0)) * (i + 0.5);
    p.row(i) << centre.x() + r * std::cos(th) * std::sin(phi), centre.y() + r * std::sin(th) * std::sin(phi),
        centre.z() + r + 5.0 + r * std::cos(phi);
  }
  return p;
}

// The earlier refinement: every shift below the grid delay, each a scan of both whole flights.
std::int64_t refine_by_scanning(const ExactPairCheck& check, const IntervalTrack& ti, const IntervalTrack& tj,
                                std::int64_t grid_delay, double step, Compatibility mode) {
  std::int64_t top = grid_delay;
  if (top == DelayMatrix::kNone) {
    const std::int64_t parked = static_cast<std::int64_t>(std::ceil(ti.count() * check.interval() / step)) + 1;
    if (check.clash_at_shift(ti, tj, parked, mode)) return DelayMatrix::kNone;
    top = parked;
  }
  for (std::int64_t m = top - 1; m >= 0; --m)
    if (check.clash_at_shift(ti, tj, m, mode)) return m + 1;
  return 0;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run(int n) {
  const DroneProfile profile = fixtures::test_profile();
  const GridSpec grid(0.2, 0.2);
  const Formation::Points starts = ground_grid(n);
  const Formation f(profile, starts, sphere(n, starts.colwise().mean().transpose()), grid, 1);
  const Compatibility mode = Compatibility::Full;
  const DelayMatrix d = f.delays(PairModes(mode));
  const ExactPairCheck check(profile, 0.02, grid.step());
  std::vector<IntervalTrack> tracks;
  std::vector<std::unique_ptr<TrackBoxes>> boxes;
  for (const auto& m : f.motions()) {
    tracks.emplace_back(profile, m, check.interval());
    boxes.push_back(std::make_unique<TrackBoxes>(check, tracks.back(), mode));
  }
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i)
    for (int j : d.neighbours(i))
      if (d.at(i, j) != 0) pairs.emplace_back(i, j);
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::int64_t> fast;
  for (auto [i, j] : pairs)
    fast.push_back(refine_pair_delay(check, tracks[i], *boxes[i], tracks[j], *boxes[j], d.at(i, j), grid.step(), mode));
  const double t_fast = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  std::size_t equal = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [i, j] = pairs[k];
    equal += refine_by_scanning(check, tracks[i], tracks[j], d.at(i, j), grid.step(), mode) == fast[k];
  }
  const double t_scan = seconds_since(t0);
  std::printf("%6d %8zu %10.2f %10.2f %8.1fx %s\n", n, pairs.size(), t_scan, t_fast, t_scan / t_fast,
              equal == pairs.size() ? "yes" : "NO");
}

}  // namespace

int main() {
  std::printf("     n    pairs     scan s    boxes s    ratio equal\n");
  for (int n : {100, 200, 400}) run(n);
  std::printf("scan = every shift below the grid delay, both whole flights; boxes = shift_clashes.hpp; one thread\n");
}
