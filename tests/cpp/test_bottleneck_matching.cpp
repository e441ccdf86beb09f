// Bottleneck matching: the threshold equals the least bottleneck over every permutation, the
// matching stays within it, and the witness is a Hall violator of the lighter edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <set>

#include "windres/schedule/bottleneck_matching.hpp"

using namespace windres;

namespace {

struct Edges {
  std::vector<std::int64_t> rows, cols;
  std::vector<double> weights;
};

// Random sparse graphs with few distinct weights (many ties), some without a perfect matching.
Edges random_edges(std::mt19937_64& rng, int n, double density) {
  Edges e;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (u(rng) < density) e.rows.push_back(r), e.cols.push_back(c), e.weights.push_back(std::floor(u(rng) * 6.0));
  return e;
}

// The least bottleneck over all permutations (n! of them), or -1 when none uses only edges.
double brute_force_bottleneck(int n, const Edges& e) {
  std::vector<std::vector<double>> w(n, std::vector<double>(n, -1.0));
  for (std::size_t k = 0; k < e.rows.size(); ++k) {
    double& x = w[e.rows[k]][e.cols[k]];
    x = x < 0 ? e.weights[k] : std::min(x, e.weights[k]);
  }
  std::vector<int> p(n);
  std::iota(p.begin(), p.end(), 0);
  double best = -1.0;
  do {
    double worst = 0.0;
    bool ok = true;
    for (int r = 0; r < n && ok; ++r) ok = w[r][p[r]] >= 0, worst = std::max(worst, w[r][p[r]]);
    if (ok && (best < 0 || worst < best)) best = worst;
  } while (std::next_permutation(p.begin(), p.end()));
  return best;
}

}  // namespace

TEST(BottleneckMatching, EqualsTheBestPermutation) {
  std::mt19937_64 rng(7);
  int perfect = 0, imperfect = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 7);
    const Edges e = random_edges(rng, n, 0.25 + 0.5 * (trial % 3) / 2.0);
    const double expected = brute_force_bottleneck(n, e);
    const BottleneckMatching got = bottleneck_matching(n, e.rows, e.cols, e.weights);
    ASSERT_EQ(got.perfect, expected >= 0) << "trial " << trial;
    if (!got.perfect) {
      ++imperfect;
      continue;
    }
    ++perfect;
    EXPECT_EQ(got.threshold, expected) << "trial " << trial;
    // The matching is a permutation over edges no heavier than the threshold.
    std::set<int> used(got.col_of_row.begin(), got.col_of_row.end());
    ASSERT_EQ(static_cast<int>(used.size()), n);
    for (int r = 0; r < n; ++r) {
      bool found = false;
      for (std::size_t k = 0; k < e.rows.size(); ++k)
        found |= e.rows[k] == r && e.cols[k] == got.col_of_row[r] && e.weights[k] <= got.threshold;
      EXPECT_TRUE(found) << "trial " << trial << " row " << r;
    }
    // The witness reaches fewer vertices than it holds along the lighter edges, and only `reached`.
    EXPECT_LT(got.reached.size(), got.witness.size()) << "trial " << trial;
    const std::set<int> witness(got.witness.begin(), got.witness.end()),
        reached(got.reached.begin(), got.reached.end());
    for (std::size_t k = 0; k < e.rows.size(); ++k) {
      const int from = static_cast<int>(got.witness_is_columns ? e.cols[k] : e.rows[k]);
      const int to = static_cast<int>(got.witness_is_columns ? e.rows[k] : e.cols[k]);
      if (e.weights[k] < got.threshold && witness.count(from)) EXPECT_TRUE(reached.count(to)) << "trial " << trial;
    }
  }
  EXPECT_GT(perfect, 100);
  EXPECT_GT(imperfect, 10);
}

TEST(BottleneckMatching, MaximumMatchingOfAPath) {
  // r0-c0, r1-c0, r1-c1, r2-c1: two edges at most (only two columns); one with only the lightest.
  const std::vector<std::int64_t> rows{0, 1, 1, 2}, cols{0, 0, 1, 1};
  const std::vector<double> w{1.0, 1.0, 3.0, 2.0};
  auto size = [&](double limit, std::vector<int> initial) {
    const std::vector<int> m = maximum_matching(3, rows, cols, w, limit, initial);
    return std::count_if(m.begin(), m.end(), [](int c) { return c >= 0; });
  };
  EXPECT_EQ(size(3.0, {}), 2);
  EXPECT_EQ(size(2.0, {}), 2);
  EXPECT_EQ(size(1.0, {}), 1);
  // A start that is no matching of the admitted edges (r1-c1 is too heavy, r2 reuses c0) is trimmed first.
  EXPECT_EQ(size(2.0, {-1, 1, 0}), 2);
  EXPECT_EQ(maximum_matching(3, rows, cols, w, 3.0, {0, 1, -1}), (std::vector<int>{0, 1, -1}));
  EXPECT_THROW(maximum_matching(2, rows, cols, w, 1.0), std::invalid_argument);
}
