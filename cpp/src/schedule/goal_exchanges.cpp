#include "windres/schedule/goal_exchanges.hpp"

#include <stdexcept>
#include <string>

#include "windres/motion/straight_line_motion.hpp"

namespace windres {
namespace {

// Smallest gain (m^2) that counts: keeps rounding from trading back and forth.
constexpr double kMinGain = 1e-9;

void check_inputs(const PointRows& starts, const PointRows& goals, const std::vector<int>& col_of_row,
                  const std::vector<int>& candidates, int per_row) {
  const auto n = static_cast<std::size_t>(starts.rows());
  if (static_cast<std::size_t>(goals.rows()) != n || col_of_row.size() != n)
    throw std::invalid_argument("exchange_goals: starts, goals and col_of_row need one row per drone");
  if (per_row < 0 || candidates.size() != n * static_cast<std::size_t>(per_row))
    throw std::invalid_argument("exchange_goals: candidates need per_row goals for every drone");
  std::vector<char> seen(n, 0);
  for (int c : col_of_row) {
    if (c < 0 || static_cast<std::size_t>(c) >= n || seen[c])
      throw std::invalid_argument("exchange_goals: col_of_row is not a permutation of the goals");
    seen[c] = 1;
  }
  for (int c : candidates)
    if (c < 0 || static_cast<std::size_t>(c) >= n)
      throw std::invalid_argument("exchange_goals: candidate goal " + std::to_string(c) + " out of range");
}

}  // namespace

std::vector<int> exchange_goals(const PointRows& starts, const PointRows& goals, std::vector<int> col_of_row,
                                const std::vector<int>& candidates, int per_row, const MotionLimits& limits,
                                double time_bound) {
  check_inputs(starts, goals, col_of_row, candidates, per_row);
  const int n = static_cast<int>(starts.rows());
  std::vector<int> row_of_col(n);
  for (int i = 0; i < n; ++i) row_of_col[col_of_row[i]] = i;
  auto squared = [&](int row, int col) { return (starts.row(row) - goals.row(col)).squaredNorm(); };
  auto within_bound = [&](int row, int col) {
    return StraightLineMotion(starts.row(row).transpose(), goals.row(col).transpose(), limits).duration() <= time_bound;
  };
  // Each trade lowers the sum by at least kMinGain, so the passes end.
  for (bool traded = true; traded;) {
    traded = false;
    for (int i = 0; i < n; ++i) {
      // The best trade for drone i among its candidates.
      int best_goal = -1;
      double best_gain = kMinGain;
      const int own_goal = col_of_row[i];
      for (int k = 0; k < per_row; ++k) {
        const int other_goal = candidates[static_cast<std::size_t>(i) * per_row + k];
        const int j = row_of_col[other_goal];
        if (j == i) continue;
        const double gain =
            squared(i, own_goal) + squared(j, other_goal) - squared(i, other_goal) - squared(j, own_goal);
        if (gain <= best_gain || !within_bound(i, other_goal) || !within_bound(j, own_goal)) continue;
        best_goal = other_goal, best_gain = gain;
      }
      if (best_goal < 0) continue;
      const int j = row_of_col[best_goal];
      col_of_row[i] = best_goal, col_of_row[j] = own_goal;
      row_of_col[best_goal] = i, row_of_col[own_goal] = j;
      traded = true;
    }
  }
  return col_of_row;
}

}  // namespace windres
