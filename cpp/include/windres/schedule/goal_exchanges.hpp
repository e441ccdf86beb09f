#pragma once
// Pairwise goal exchanges that lower the sum of squared flight distances (CAPT's objective) while
// every flight stays within a time bound: the tie-break of the bottleneck assignment where an exact
// least-squares matching is too slow. Two drones trade goals when that shortens their squared
// distances and neither new flight is slower than the bound. Each drone in turn makes its best trade
// with the owner of one of its candidate goals, in passes until no trade helps (a local optimum: no
// drone can trade with a candidate goal's owner for the better).
#include <Eigen/Core>
#include <vector>

#include "windres/geometry/drone_profile.hpp"

namespace windres {

using PointRows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// col_of_row: goal of each drone, a permutation of [0, n). candidates: row i's candidate goals are
// candidates[i * per_row .. (i + 1) * per_row). Returns the improved permutation.
std::vector<int> exchange_goals(const PointRows& starts, const PointRows& goals, std::vector<int> col_of_row,
                                const std::vector<int>& candidates, int per_row, const MotionLimits& limits,
                                double time_bound);

}  // namespace windres
