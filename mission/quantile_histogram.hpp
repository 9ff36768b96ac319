// A fixed-bin histogram of a quantity for its quantiles (the curb distances a teaching accepted), so that
// one stray reading moves a learned bound by nothing instead of by itself. No heap; O(Bins) per quantile.
#pragma once
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gd::mission {

template <std::size_t Bins>
class QuantileHistogram {
  static_assert(Bins >= 2 && Bins <= 65536, "a histogram of 2 to 65536 bins");

 public:
  // Values in [lo, lo + Bins * bin_width); outside it they count in the first or last bin.
  QuantileHistogram(double lo, double bin_width) : lo_(lo), bin_(bin_width) { assert(bin_width > 0); }

  void clear() {
    counts_.fill(0);
    n_ = 0;
  }
  void add(double v) {
    if (!std::isfinite(v)) return;
    const double k = std::floor((v - lo_) / bin_);
    const std::size_t i = k < 0 ? 0 : k >= static_cast<double>(Bins) ? Bins - 1 : static_cast<std::size_t>(k);
    ++counts_[i];
    ++n_;
  }
  std::uint32_t count() const { return n_; }
  // The value below which a share q (0..1) of the added values lie, to a bin's width (the bin's centre);
  // q = 0 is the smallest value's bin, q = 1 the largest's. NaN when nothing was added.
  double quantile(double q) const {
    if (n_ == 0) return std::nan("");
    assert(q >= 0 && q <= 1);
    // Nearest rank: the r-th smallest value, r = ceil(q * n) (at least 1).
    const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n_))));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < Bins; ++i) {
      seen += counts_[i];
      if (seen >= rank) return lo_ + (static_cast<double>(i) + 0.5) * bin_;
    }
    return lo_ + (static_cast<double>(Bins) - 0.5) * bin_;
  }

 private:
  double lo_, bin_;
  std::array<std::uint32_t, Bins> counts_{};
  std::uint32_t n_ = 0;
};

}  // namespace gd::mission
