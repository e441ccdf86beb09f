#include "windres/schedule/schedule_search.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace windres {

namespace {

// Start steps of `order` from position `from` on (earlier positions are kept), Theorem 1.
void propagate(const DelayMatrix& d, const std::vector<int>& order, const std::vector<int>& pos, std::size_t from,
               bool independent_pairs, std::vector<std::int64_t>& start) {
  for (std::size_t b = from; b < order.size(); ++b) {
    const int kb = order[b];
    // Paper formula: delta >= 0 for every pair makes start times non-decreasing along the order.
    std::int64_t t = (!independent_pairs && b > 0) ? start[order[b - 1]] : 0;
    for (const DelayMatrix::Partner& a : d.incoming(kb))
      if (pos[a.drone] < static_cast<int>(b)) t = std::max(t, start[a.drone] + a.delay);
    start[kb] = t;
  }
}

double makespan_of(const std::vector<std::int64_t>& start, const std::vector<double>& durations, double step,
                   int* critical) {
  double m = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    const double f = start[i] * step + durations[i];
    if (f > m || (critical && *critical < 0)) {
      m = std::max(m, f);
      if (critical) *critical = static_cast<int>(i);
    }
  }
  return m;
}

std::string describe_blocking(const DelayMatrix& d, const std::vector<std::pair<int, int>>& pairs) {
  std::ostringstream msg;
  msg << "no valid ordering exists: ";
  const std::size_t shown = std::min<std::size_t>(pairs.size(), 10);
  for (std::size_t k = 0; k < shown; ++k) {
    msg << (k ? ", " : "") << "drones " << pairs[k].first << " and " << pairs[k].second;
  }
  if (pairs.size() > shown) msg << " and " << pairs.size() - shown << " more pairs";
  msg << (pairs.size() == 1 ? " block" : " block") << " each other in either order (e.g. head-on on one line, or each "
      << "parked on the other's path); change the assignment, the goals or the profile";
  (void)d;
  return msg.str();
}

// A random topological order of the must-precede graph (Kahn with random priorities).
std::vector<int> random_feasible_order(const DelayMatrix& d, std::mt19937_64& rng,
                                       const std::vector<double>* prefer_long) {
  const int n = d.size();
  std::vector<int> indegree(n, 0);
  for (int i = 0; i < n; ++i)
    for (int j : d.neighbours(i))
      if (d.must_precede(j, i)) ++indegree[i];
  std::vector<double> priority(n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) priority[i] = prefer_long ? (*prefer_long)[i] : u(rng);
  auto cmp = [&](int a, int b) { return priority[a] < priority[b]; };
  std::vector<int> ready;
  for (int i = 0; i < n; ++i)
    if (indegree[i] == 0) ready.push_back(i);
  std::make_heap(ready.begin(), ready.end(), cmp);
  std::vector<int> order;
  order.reserve(n);
  while (!ready.empty()) {
    std::pop_heap(ready.begin(), ready.end(), cmp);
    const int i = ready.back();
    ready.pop_back();
    order.push_back(i);
    for (int j : d.neighbours(i)) {
      if (d.must_precede(i, j) && --indegree[j] == 0) {
        ready.push_back(j);
        std::push_heap(ready.begin(), ready.end(), cmp);
      }
    }
  }
  if (static_cast<int>(order.size()) == n) return order;
  // A cycle of must-precede relations: report pairs on it.
  std::vector<std::pair<int, int>> stuck;
  for (int i = 0; i < n; ++i) {
    if (indegree[i] == 0) continue;
    for (int j : d.neighbours(i))
      if (i < j && indegree[j] > 0 && (d.must_precede(i, j) || d.must_precede(j, i))) stuck.emplace_back(i, j);
  }
  std::ostringstream msg;
  msg << "no valid ordering exists: the drones ";
  const std::size_t shown = std::min<std::size_t>(stuck.size(), 10);
  for (std::size_t k = 0; k < shown; ++k) msg << (k ? ", " : "") << stuck[k].first << "-" << stuck[k].second;
  msg << " form a cycle of drones that each must fly before the next; change the assignment, the goals or the profile";
  throw std::runtime_error(msg.str());
}

// Can positions p < q of `order` be swapped without breaking a must-precede relation? Only a
// constrained partner can be bound to x or y, so their partners placed between p and q are looked at,
// not every drone in between (the same answer; at 16,000 drones a few dozen tests instead of thousands).
bool swap_keeps_feasible(const DelayMatrix& d, const std::vector<int>& order, const std::vector<int>& pos,
                         std::size_t p, std::size_t q) {
  const int x = order[p], y = order[q];
  if (d.must_precede(x, y)) return false;
  auto between = [&](int z) { return pos[z] > static_cast<int>(p) && pos[z] < static_cast<int>(q); };
  for (int z : d.neighbours(x))
    if (between(z) && d.must_precede(x, z)) return false;
  for (int z : d.neighbours(y))
    if (between(z) && d.must_precede(z, y)) return false;
  return true;
}

}  // namespace

std::vector<std::int64_t> schedule_from_order(const DelayMatrix& delays, const std::vector<int>& order,
                                              bool independent_pairs) {
  const int n = delays.size();
  if (static_cast<int>(order.size()) != n)
    throw std::invalid_argument("schedule: the order must list every drone once");
  std::vector<int> pos(n, -1);
  for (int b = 0; b < n; ++b) {
    if (order[b] < 0 || order[b] >= n || pos[order[b]] >= 0)
      throw std::invalid_argument("schedule: the order must list every drone once");
    pos[order[b]] = b;
  }
  for (int b = 0; b < n; ++b)
    for (int a : delays.neighbours(order[b]))
      if (pos[a] < b && !delays.exists(a, order[b]))
        throw std::invalid_argument("schedule: delta from drone " + std::to_string(a) + " to drone " +
                                    std::to_string(order[b]) + " does not exist, so " + std::to_string(a) +
                                    " cannot fly first");
  std::vector<std::int64_t> start(n, 0);
  propagate(delays, order, pos, 0, independent_pairs, start);
  return start;
}

Schedule optimize_schedule(const DelayMatrix& d, const std::vector<double>& durations, double step,
                           const ScheduleOptions& opt) {
  const int n = d.size();
  if (static_cast<int>(durations.size()) != n) throw std::invalid_argument("schedule: one duration per drone needed");
  if (opt.k_max < 1 || opt.restarts < 1) throw std::invalid_argument("schedule: k_max and restarts must be >= 1");
  Schedule best;
  best.lower_bound = n ? *std::max_element(durations.begin(), durations.end()) : 0.0;
  best.makespan = std::numeric_limits<double>::infinity();
  if (n == 0) {
    best.makespan = 0.0;
    return best;
  }
  // Pairs that block each other in both orders make every ordering invalid.
  std::vector<std::pair<int, int>> blocking;
  for (int i = 0; i < n; ++i)
    for (int j : d.neighbours(i))
      if (i < j && !d.exists(i, j) && !d.exists(j, i)) blocking.emplace_back(i, j);
  if (!blocking.empty()) throw std::runtime_error(describe_blocking(d, blocking));

  std::mt19937_64 rng(opt.seed);
  std::vector<int> order, pos(n);
  std::vector<std::int64_t> start(n, 0), saved(n);
  for (int restart = 0; restart < opt.restarts; ++restart) {
    // The first start flies the longest flights first (a good greedy ordering); later ones are random.
    order = random_feasible_order(d, rng, restart == 0 ? &durations : nullptr);
    for (int b = 0; b < n; ++b) pos[order[b]] = b;
    propagate(d, order, pos, 0, opt.independent_pairs, start);
    ++best.evaluations;
    int critical = -1;
    double current = makespan_of(start, durations, step, &critical);
    if (current < best.makespan) {
      best.makespan = current;
      best.order = order;
      best.start_steps = start;
      ++best.improvements;
    }
    if (n < 2) continue;
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::bernoulli_distribution follow_conflict(0.5);
    for (int k = 1; k <= opt.k_max; ++k) {
      // Min-conflict move: half of the time move the drone that finishes last to an earlier place;
      // otherwise swap two random drones.
      std::size_t p, q;
      if (follow_conflict(rng) && pos[critical] > 0) {
        q = pos[critical];
        p = std::uniform_int_distribution<std::size_t>(0, q - 1)(rng);
      } else {
        p = pick(rng);
        q = pick(rng);
        if (p == q) continue;
        if (p > q) std::swap(p, q);
      }
      if (!swap_keeps_feasible(d, order, pos, p, q)) continue;
      std::swap(order[p], order[q]);
      pos[order[p]] = static_cast<int>(p);
      pos[order[q]] = static_cast<int>(q);
      saved = start;
      propagate(d, order, pos, p, opt.independent_pairs, start);
      ++best.evaluations;
      int c = -1;
      const double l = makespan_of(start, durations, step, &c);
      if (l < current) {
        current = l;
        critical = c;
        k = 0;  // Algorithm 1, line 9: an improvement resets the swap budget
        if (l < best.makespan) {
          best.makespan = l;
          best.order = order;
          best.start_steps = start;
          ++best.improvements;
        }
      } else {  // line 10: undo the swap
        std::swap(order[p], order[q]);
        pos[order[p]] = static_cast<int>(p);
        pos[order[q]] = static_cast<int>(q);
        start = saved;
      }
    }
  }
  return best;
}

}  // namespace windres
