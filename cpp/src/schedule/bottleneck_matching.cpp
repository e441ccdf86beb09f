#include "windres/schedule/bottleneck_matching.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace windres {
namespace {

constexpr int kFree = -1;
constexpr int kUnreached = std::numeric_limits<int>::max();

// Each vertex's neighbours, lightest first, and how many of them the current threshold admits.
struct SortedAdjacency {
  std::vector<std::int64_t> begin;  // n + 1 offsets
  std::vector<int> to;
  std::vector<double> weight;
  std::vector<std::int64_t> end;  // begin[v] + admitted neighbours of v

  SortedAdjacency(int n, const std::vector<std::int64_t>& from, const std::vector<std::int64_t>& other,
                  const std::vector<double>& w)
      : begin(n + 1, 0), to(from.size()), weight(from.size()), end(n) {
    for (std::int64_t v : from) ++begin[v + 1];
    std::partial_sum(begin.begin(), begin.end(), begin.begin());
    std::vector<std::int64_t> order(from.size()), next(begin.begin(), begin.end() - 1);
    for (std::size_t k = 0; k < from.size(); ++k) order[next[from[k]]++] = static_cast<std::int64_t>(k);
    for (int v = 0; v < n; ++v)
      std::sort(order.begin() + begin[v], order.begin() + begin[v + 1],
                [&](std::int64_t a, std::int64_t b) { return w[a] < w[b]; });
    for (std::size_t k = 0; k < order.size(); ++k) to[k] = static_cast<int>(other[order[k]]), weight[k] = w[order[k]];
    admit(std::numeric_limits<double>::infinity(), false);
  }

  // Admit the edges with weight <= limit (strict: < limit).
  void admit(double limit, bool strict) {
    for (std::size_t v = 0; v + 1 < begin.size(); ++v) {
      const auto first = weight.begin() + begin[v], last = weight.begin() + begin[v + 1];
      end[v] = (strict ? std::lower_bound(first, last, limit) : std::upper_bound(first, last, limit)) - weight.begin();
    }
  }
};

// Hopcroft-Karp on the admitted edges, growing a given matching to a maximum one.
class HopcroftKarp {
 public:
  HopcroftKarp(const SortedAdjacency& g, std::vector<int>& col_of_row, std::vector<int>& row_of_col)
      : g_(g), col_of_row_(col_of_row), row_of_col_(row_of_col), layer_(col_of_row.size()), next_(col_of_row.size()) {}

  void run() {
    fill_greedily();
    while (layer_free_rows()) {
      for (std::size_t r = 0; r < next_.size(); ++r) next_[r] = g_.begin[r];
      for (std::size_t r = 0; r < col_of_row_.size(); ++r)
        if (col_of_row_[r] == kFree) augment(static_cast<int>(r));
    }
  }

 private:
  const SortedAdjacency& g_;
  std::vector<int>& col_of_row_;
  std::vector<int>& row_of_col_;
  std::vector<int> layer_, queue_, stack_;
  std::vector<std::int64_t> next_;

  void fill_greedily() {
    for (std::size_t r = 0; r < col_of_row_.size(); ++r)
      for (std::int64_t k = g_.begin[r]; col_of_row_[r] == kFree && k < g_.end[r]; ++k)
        if (row_of_col_[g_.to[k]] == kFree) col_of_row_[r] = g_.to[k], row_of_col_[g_.to[k]] = static_cast<int>(r);
  }

  // Breadth-first layers of rows along alternating paths from the free rows; true if one reaches a free column.
  bool layer_free_rows() {
    queue_.clear();
    for (std::size_t r = 0; r < col_of_row_.size(); ++r) {
      layer_[r] = col_of_row_[r] == kFree ? 0 : kUnreached;
      if (col_of_row_[r] == kFree) queue_.push_back(static_cast<int>(r));
    }
    int free_layer = kUnreached;
    for (std::size_t q = 0; q < queue_.size(); ++q) {
      const int r = queue_[q];
      if (layer_[r] >= free_layer) continue;
      for (std::int64_t k = g_.begin[r]; k < g_.end[r]; ++k) {
        const int mate = row_of_col_[g_.to[k]];
        if (mate == kFree) {
          free_layer = std::min(free_layer, layer_[r] + 1);
        } else if (layer_[mate] == kUnreached) {
          layer_[mate] = layer_[r] + 1;
          queue_.push_back(mate);
        }
      }
    }
    return free_layer != kUnreached;
  }

  // Depth-first along the layers from a free row (an explicit stack: paths can be thousands long).
  bool augment(int root) {
    stack_.assign(1, root);
    while (!stack_.empty()) {
      const int r = stack_.back();
      if (next_[r] == g_.end[r]) {
        layer_[r] = kUnreached;  // a dead end for the rest of this phase
        stack_.pop_back();
        if (!stack_.empty()) ++next_[stack_.back()];
        continue;
      }
      const int c = g_.to[next_[r]];
      const int mate = row_of_col_[c];
      if (mate == kFree) {
        for (int y : stack_) col_of_row_[y] = g_.to[next_[y]], row_of_col_[g_.to[next_[y]]] = y;
        return true;
      }
      if (layer_[mate] == layer_[r] + 1) stack_.push_back(mate);
      else ++next_[r];
    }
    return false;
  }
};

// Grow `col_of_row` (kept where it is an admitted edge, each column once) to a maximum matching; true if perfect.
bool grow_to_maximum(const SortedAdjacency& g, std::vector<int>& col_of_row) {
  std::vector<int> row_of_col(col_of_row.size(), kFree);
  for (std::size_t r = 0; r < col_of_row.size(); ++r) {
    const int c = col_of_row[r];
    if (c == kFree) continue;
    const auto first = g.to.begin() + g.begin[r], last = g.to.begin() + g.end[r];
    if (c >= 0 && c < static_cast<int>(row_of_col.size()) && row_of_col[c] == kFree &&
        std::find(first, last, c) != last)
      row_of_col[c] = static_cast<int>(r);
    else col_of_row[r] = kFree;
  }
  HopcroftKarp(g, col_of_row, row_of_col).run();
  return std::none_of(col_of_row.begin(), col_of_row.end(), [](int c) { return c == kFree; });
}

// Vertices reachable along alternating paths from the free vertices of `from`'s side: the witness
// (that side) and its neighbours (the other side). `mate_of_other` maps the other side back.
void alternating_reach(const SortedAdjacency& from, const std::vector<int>& mate_of_from,
                       const std::vector<int>& mate_of_other, std::vector<int>& witness, std::vector<int>& reached) {
  std::vector<char> seen(mate_of_from.size(), 0), touched(mate_of_other.size(), 0);
  witness.clear();
  reached.clear();
  for (std::size_t v = 0; v < mate_of_from.size(); ++v)
    if (mate_of_from[v] == kFree) seen[v] = 1, witness.push_back(static_cast<int>(v));
  for (std::size_t q = 0; q < witness.size(); ++q)
    for (std::int64_t k = from.begin[witness[q]]; k < from.end[witness[q]]; ++k) {
      const int u = from.to[k];
      if (touched[u]) continue;
      touched[u] = 1;
      reached.push_back(u);
      const int back = mate_of_other[u];
      if (back != kFree && !seen[back]) seen[back] = 1, witness.push_back(back);
    }
  std::sort(witness.begin(), witness.end());
  std::sort(reached.begin(), reached.end());
}

void check_edges(int n, const std::vector<std::int64_t>& rows, const std::vector<std::int64_t>& cols,
                 const std::vector<double>& weights) {
  if (n < 0) throw std::invalid_argument("bottleneck matching: negative size " + std::to_string(n));
  if (rows.size() != cols.size() || rows.size() != weights.size())
    throw std::invalid_argument("bottleneck matching: rows, cols and weights differ in length");
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k] < 0 || rows[k] >= n || cols[k] < 0 || cols[k] >= n)
      throw std::invalid_argument("bottleneck matching: edge " + std::to_string(k) + " leaves [0, " +
                                  std::to_string(n) + ")");
}

}  // namespace

std::vector<int> maximum_matching(int n, const std::vector<std::int64_t>& rows, const std::vector<std::int64_t>& cols,
                                  const std::vector<double>& weights, double limit, const std::vector<int>& initial) {
  check_edges(n, rows, cols, weights);
  SortedAdjacency g(n, rows, cols, weights);
  g.admit(limit, false);
  std::vector<int> col_of_row = initial;
  col_of_row.resize(n, kFree);
  grow_to_maximum(g, col_of_row);
  return col_of_row;
}

BottleneckMatching bottleneck_matching(int n, const std::vector<std::int64_t>& rows,
                                       const std::vector<std::int64_t>& cols, const std::vector<double>& weights,
                                       const std::vector<int>& initial) {
  check_edges(n, rows, cols, weights);
  BottleneckMatching out;
  if (n == 0) {
    out.perfect = true;
    return out;
  }
  SortedAdjacency by_row(n, rows, cols, weights), by_col(n, cols, rows, weights);
  // Every row and column needs an edge: the heaviest of their lightest edges bounds T from below.
  double floor = -std::numeric_limits<double>::infinity();
  int floor_vertex = 0;
  bool floor_is_column = false;
  for (const SortedAdjacency* g : {&by_row, &by_col})
    for (int v = 0; v < n; ++v) {
      if (g->begin[v] == g->begin[v + 1]) {
        out.col_of_row.assign(n, kFree);
        return out;
      }
      if (g->weight[g->begin[v]] > floor)
        floor = g->weight[g->begin[v]], floor_vertex = v, floor_is_column = g == &by_col;
    }
  std::vector<double> values(weights.begin(), weights.end());
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  std::size_t lo = std::lower_bound(values.begin(), values.end(), floor) - values.begin(), hi = values.size() - 1;
  std::vector<int> best = initial;
  best.resize(n, kFree);
  by_row.admit(values[hi], false);
  if (!grow_to_maximum(by_row, best)) {
    out.col_of_row = std::move(best);  // a maximum matching of all the edges
    return out;
  }
  std::vector<int> at_floor = best;
  by_row.admit(values[lo], false);
  if (grow_to_maximum(by_row, at_floor)) {
    hi = lo;
    best = std::move(at_floor);
  } else {
    ++lo;
  }
  while (lo < hi) {  // the matching at hi is perfect; start each test from it
    const std::size_t mid = lo + (hi - lo) / 2;
    std::vector<int> trial = best;
    by_row.admit(values[mid], false);
    if (grow_to_maximum(by_row, trial)) {
      hi = mid;
      best = std::move(trial);
    } else {
      lo = mid + 1;
    }
  }
  out.perfect = true;
  out.threshold = values[hi];
  out.col_of_row = best;
  if (out.threshold == floor) {  // the floor vertex has no lighter edge at all: it alone is the witness
    out.witness_is_columns = floor_is_column;
    out.witness = {floor_vertex};
    return out;
  }
  // The witness: a maximum matching of the lighter edges and what its free vertices reach.
  std::vector<int> col_of_row = best;
  by_row.admit(out.threshold, true);
  grow_to_maximum(by_row, col_of_row);
  std::vector<int> row_of_col(n, kFree);
  for (int r = 0; r < n; ++r)
    if (col_of_row[r] != kFree) row_of_col[col_of_row[r]] = r;
  by_col.admit(out.threshold, true);
  std::vector<int> row_witness, row_reached;
  alternating_reach(by_row, col_of_row, row_of_col, row_witness, row_reached);
  alternating_reach(by_col, row_of_col, col_of_row, out.witness, out.reached);
  out.witness_is_columns = true;
  if (row_witness.size() <= out.witness.size()) {
    out.witness = std::move(row_witness);
    out.reached = std::move(row_reached);
    out.witness_is_columns = false;
  }
  return out;
}

}  // namespace windres
