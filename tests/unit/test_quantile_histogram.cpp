// The fixed-bin histogram's quantiles against the nearest-rank quantiles of the sorted values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mission/quantile_histogram.hpp"

namespace gd::mission {
namespace {

TEST(QuantileHistogram, QuantilesAreTheSortedValuesNearestRankToABinsWidth) {
  std::mt19937 rng(7);
  std::normal_distribution<double> near(1.0, 0.04);
  std::uniform_real_distribution<double> stray(0.3, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    QuantileHistogram<800> h(0.0, 0.005);
    std::vector<double> v;
    const int n = 50 + trial * 37;
    for (int i = 0; i < n; ++i) {
      const double x = i % 25 == 0 ? stray(rng) : near(rng);
      v.push_back(x);
      h.add(x);
    }
    std::sort(v.begin(), v.end());
    ASSERT_EQ(h.count(), static_cast<std::uint32_t>(n));
    for (double q : {0.0, 0.02, 0.1, 0.5, 0.9, 0.98, 1.0}) {
      const std::size_t rank = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(q * n)));
      // The bin's centre is within half a bin of every value in it.
      EXPECT_NEAR(h.quantile(q), v[rank - 1], 0.0025 + 1e-12) << "n " << n << " q " << q;
    }
  }
}

TEST(QuantileHistogram, ValuesOutsideItsRangeCountInTheEndBinsAndNothingAddedIsNaN) {
  QuantileHistogram<10> h(1.0, 0.1);  // [1, 2)
  EXPECT_TRUE(std::isnan(h.quantile(0.5)));
  h.add(-5);
  h.add(1.55);
  h.add(9);
  h.add(std::nan(""));  // not counted
  EXPECT_EQ(h.count(), 3u);
  EXPECT_NEAR(h.quantile(0), 1.05, 1e-12);
  EXPECT_NEAR(h.quantile(0.5), 1.55, 1e-12);
  EXPECT_NEAR(h.quantile(1), 1.95, 1e-12);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_TRUE(std::isnan(h.quantile(0.5)));
}

}  // namespace
}  // namespace gd::mission
