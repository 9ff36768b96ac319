// The standing cue's colour cut between neighbouring pixels, against a floating-point statement of the rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "vision/obstacle_standing.hpp"

namespace gd::vision {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

// The cue's cut with the detector's defaults over a sunlit ground of R+G+B = 400 (dark below 60).
ColourCut default_cut() {
  const ObstacleParams p;
  return {p.chroma_min_sum, static_cast<int>(std::lround(p.dark_ratio * 400)), static_cast<int>(std::lround(p.chroma_cut_dark_ratio * 8)),
          std::lround(p.chroma_cut * 1024)};
}

// The rule as the docs state it, in doubles. Returns -1 where the chroma distance lies within 1e-9 of
// the bound (the integer form decides those by its rounding).
int reference(const ColourCut& k, const Rgb& a, const Rgb& b) {
  const int sa = a[0] + a[1] + a[2], sb = b[0] + b[1] + b[2];
  // Without chroma (too dark): joins only a dark neighbour.
  if (sa < k.min_sum) return sb >= k.dark_sum;
  if (sb < k.min_sum) return sa >= k.dark_sum;
  double bound = k.cut_q / 1024.0;
  if (sa < k.dark_sum || sb < k.dark_sum) {
    const int hi = std::max(sa, sb), lo = std::min(sa, sb);
    if (k.dark_ratio_x8 > 0 && hi >= k.dark_sum && hi >= (k.dark_ratio_x8 / 8.0) * lo) return 1;  // dark beside far brighter
    bound *= 2;  // both dark: noisier chroma
  }
  const double d = std::abs((a[0] - a[1]) / double(sa) - (b[0] - b[1]) / double(sb)) + std::abs((a[2] - a[1]) / double(sa) - (b[2] - b[1]) / double(sb));
  if (std::abs(d - bound) < 1e-9) return -1;
  return d > bound;
}

bool cut(const ColourCut& k, const Rgb& a, const Rgb& b) { return k.differs(a.data(), b.data()); }

TEST(ColourCut, NamedCases) {
  const ColourCut k = default_cut();
  ASSERT_EQ(k.dark_sum, 60);
  // Seed 11 frame 22's black bin (R+G+B 31) beside sunlit grass: cut by brightness, whatever its chroma.
  EXPECT_TRUE(cut(k, {9, 9, 13}, {70, 120, 50}));
  // The same bin pixel beside its own neighbour: joined.
  EXPECT_FALSE(cut(k, {9, 9, 13}, {10, 12, 10}));
  // A dark pixel beside one less than twice as bright (its own face a shade lighter): by chroma, twice as wide.
  EXPECT_FALSE(cut(k, {15, 20, 15}, {25, 30, 25}));
  // Without chroma (sum 20): joins a dark neighbour, not a lit one.
  EXPECT_FALSE(cut(k, {5, 8, 7}, {15, 20, 15}));
  EXPECT_TRUE(cut(k, {5, 8, 7}, {100, 100, 100}));
  EXPECT_TRUE(cut(k, {100, 100, 100}, {5, 8, 7}));
  // Two lit pixels: the same colour in sun and shade joins; red against gray is cut.
  EXPECT_FALSE(cut(k, {200, 60, 50}, {100, 30, 25}));
  EXPECT_TRUE(cut(k, {200, 60, 50}, {110, 110, 110}));
  // Off (ratio 0): a dark pixel beside a lit one of its chroma joins.
  ColourCut off = k;
  off.dark_ratio_x8 = 0;
  EXPECT_FALSE(off.differs(Rgb{20, 12, 10}.data(), Rgb{100, 60, 50}.data()));
  EXPECT_TRUE(k.differs(Rgb{20, 12, 10}.data(), Rgb{100, 60, 50}.data()));
}

TEST(ColourCut, AgreesWithTheRuleInDoubles) {
  std::mt19937 rng(7);
  for (const int ground_sum : {150, 400, 700}) {
    ColourCut k = default_cut();
    k.dark_sum = static_cast<int>(std::lround(0.15 * ground_sum));
    int decided = 0, cuts = 0;
    for (int i = 0; i < 200000; ++i) {
      // Half of the pairs dark, so that every branch is walked.
      const int top = i % 2 ? 256 : 40;
      std::uniform_int_distribution<int> v(0, top - 1);
      const Rgb a{static_cast<std::uint8_t>(v(rng)), static_cast<std::uint8_t>(v(rng)), static_cast<std::uint8_t>(v(rng))};
      Rgb b{static_cast<std::uint8_t>(v(rng)), static_cast<std::uint8_t>(v(rng)), static_cast<std::uint8_t>(v(rng))};
      if (i % 4 < 2) {
        // A neighbour of a's colour in other light, with noise: the pairs near the bound.
        const double f = std::uniform_real_distribution<double>(0.3, 3.0)(rng);
        std::uniform_int_distribution<int> noise(-6, 6);
        for (int ch = 0; ch < 3; ++ch) b[ch] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(std::lround(a[ch] * f)) + noise(rng), 0, 255));
      }
      const int want = reference(k, a, b);
      if (want < 0) continue;
      ++decided;
      cuts += want;
      ASSERT_EQ(cut(k, a, b), want == 1) << "ground " << ground_sum << ": (" << int(a[0]) << "," << int(a[1]) << "," << int(a[2]) << ") vs (" << int(b[0])
                                        << "," << int(b[1]) << "," << int(b[2]) << ")";
    }
    EXPECT_GT(decided, 190000);
    EXPECT_GT(cuts, decided / 10) << "both outcomes walked";
    EXPECT_LT(cuts, decided * 9 / 10) << "both outcomes walked";
  }
}

}  // namespace
}  // namespace gd::vision
