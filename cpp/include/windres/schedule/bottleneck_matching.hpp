#pragma once
// Bottleneck matching on a sparse bipartite graph: n drones (rows), n goals (columns), each edge
// weighted by its flight time. The least threshold T whose edges (weight <= T) hold a perfect
// matching is found by binary search over the edge weights; each test is a Hopcroft-Karp maximum
// matching started from the last perfect matching found (only the drones whose edges were dropped
// are free), so most tests take a few augmentations instead of a whole matching.
#include <cstdint>
#include <vector>

namespace windres {

struct BottleneckMatching {
  bool perfect = false;          // false: the edges hold no perfect matching at all
  double threshold = 0.0;        // least T whose edges hold a perfect matching
  std::vector<int> col_of_row;   // a perfect matching within T (!perfect: a maximum one, -1 = unmatched)
  // A Hall witness that T cannot be lowered: with the edges lighter than T, these rows (or, when
  // witness_is_columns, these columns) reach only `reached` on the other side, one fewer or more.
  // Adding an edge from a witness vertex to a vertex outside `reached`, lighter than T, is the only
  // way a larger graph can have a lower threshold.
  bool witness_is_columns = false;
  std::vector<int> witness;
  std::vector<int> reached;
};

// rows[k] -> cols[k] with weights[k]; indices in [0, n). Duplicate edges are allowed. `initial`
// (column of each row, -1 = none; kept where it is an edge) starts the search, e.g. the maximum
// matching of an earlier call on fewer edges.
BottleneckMatching bottleneck_matching(int n, const std::vector<std::int64_t>& rows,
                                       const std::vector<std::int64_t>& cols, const std::vector<double>& weights,
                                       const std::vector<int>& initial = {});

// A maximum matching of the edges with weight <= limit, grown from `initial` (column of each row,
// -1 = unmatched).
std::vector<int> maximum_matching(int n, const std::vector<std::int64_t>& rows, const std::vector<std::int64_t>& cols,
                                  const std::vector<double>& weights, double limit,
                                  const std::vector<int>& initial = {});

}  // namespace windres
