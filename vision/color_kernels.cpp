// HSI conversions and the fused colour threshold kernels.
#include "color_kernels.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "color_threshold_simd.hpp"
#include "vec_clones.hpp"

namespace gd::vision {
namespace {
constexpr double kPi = 3.14159265358979323846;

// 65536 / sum for sum in 1..765: S x 255 = 255 - (765 min / sum) without a division.
constexpr std::array<std::uint32_t, 766> make_recip() {
  std::array<std::uint32_t, 766> t{};
  for (int s = 1; s < 766; ++s) t[s] = static_cast<std::uint32_t>((765u * 65536u + s / 2) / s);
  return t;
}
constexpr std::array<std::uint32_t, 766> kRecip765 = make_recip();
}  // namespace

void rgb_to_hsi(int r, int g, int b, double& h_deg, double& s, double& i) {
  const int sum = r + g + b;
  i = sum / 765.0;
  s = sum > 0 ? 1.0 - 3.0 * std::min({r, g, b}) / sum : 0.0;
  const double a = 2.0 * r - g - b, bb = std::sqrt(3.0) * (g - b);
  h_deg = (a == 0 && bb == 0) ? 0.0 : std::atan2(bb, a) * 180.0 / kPi;
  if (h_deg < 0) h_deg += 360.0;
}

HueSatTest::HueSatTest(const HueSatRange& r) : any_hue(r.any_hue) {
  double span = std::fmod(r.h_max_deg - r.h_min_deg + 720.0, 360.0);
  if (r.h_max_deg - r.h_min_deg >= 360.0) any_hue = true;
  wide = span > 180.0;
  const double h0 = r.h_min_deg * kPi / 180, h1 = r.h_max_deg * kPi / 180;
  // p = (a, sqrt(3) bb); cross(u, p) = cos h sqrt(3) bb - sin h a.
  c0 = static_cast<std::int32_t>(std::lround(1024 * std::sqrt(3.0) * std::cos(h0)));
  s0 = static_cast<std::int32_t>(std::lround(1024 * std::sin(h0)));
  c1 = static_cast<std::int32_t>(std::lround(1024 * std::sqrt(3.0) * std::cos(h1)));
  s1 = static_cast<std::int32_t>(std::lround(1024 * std::sin(h1)));
  k_lo = static_cast<std::int32_t>(std::lround(1024 * (1.0 - std::clamp<double>(r.s_min, 0, 1))));
  k_hi = static_cast<std::int32_t>(std::lround(1024 * (1.0 - std::clamp<double>(r.s_max, 0, 1))));
  // One edge's form w_r (R - B) + w_g (G - B), +-(-2 sin h, sqrt(3) cos h + sin h) scaled so that the
  // pixel that maximizes it (255 on the positive weights, w_b = -w_r - w_g) stays <= 255 x 128.
  auto edge = [](double h, double sign, std::int16_t& wr, std::int16_t& wg) {
    const double ur = sign * -2.0 * std::sin(h), ug = sign * (std::sqrt(3.0) * std::cos(h) + std::sin(h));
    auto pos_sum = [](double a, double b) { return (std::abs(a) + std::abs(b) + std::abs(a + b)) / 2; };
    for (double k = 128.0 / pos_sum(ur, ug);; k *= 0.995) {
      const long ir = std::lround(k * ur), ig = std::lround(k * ug);
      if (pos_sum(static_cast<double>(ir), static_cast<double>(ig)) <= 128.0) {
        wr = static_cast<std::int16_t>(ir);
        wg = static_cast<std::int16_t>(ig);
        return;
      }
    }
  };
  edge(h0, 1.0, q.r0, q.g0);   // cross(u0, p) >= 0
  edge(h1, -1.0, q.r1, q.g1);  // cross(p, u1) >= 0
  auto q16 = [](double smax_or_min) { return static_cast<std::uint16_t>(std::lround(65536.0 * 2.0 * (1.0 - std::clamp(smax_or_min, 0.0, 1.0)) / 3.0)); };
  q.q_lo = q16(r.s_min);
  q.q_hi = q16(r.s_max);
  q.s_lo = r.s_min > 0;
  q.s_hi = r.s_max < 1 && q.q_hi > 0;
  q.mode = any_hue ? 0 : (wide ? 2 : 1);
}

namespace {
// One row, the hue mode and which saturation bounds apply fixed at compile time, so that the body is
// straight-line 16-bit integer code the compiler vectorizes (16 pixels per AVX2 operation in its clone on
// x86-64, see vec_clones.hpp; 8 per NEON one). Every value fits int16 (128 min <= 32640, hi16 < 32640),
// and the hue forms <= 255 x 128 by the choice of their weights; their products wrap in 16 bits, the sums
// do not.
inline std::int16_t mulhu(std::uint16_t a, std::uint16_t b) { return static_cast<std::int16_t>((static_cast<std::uint32_t>(a) * b) >> 16); }
template <int kMode, bool kSmax, bool kSmin>  // kMode 0: any hue, 1: narrow wedge, 2: wide wedge
GD_VEC_CLONES void threshold_row(const std::uint8_t* __restrict p, std::uint8_t* __restrict out, int w, std::int16_t r0, std::int16_t g0,
                                 std::int16_t r1, std::int16_t g1, std::uint16_t qlo, std::uint16_t qhi) {
  for (int c = 0; c < w; ++c) {
    const std::int16_t R = p[3 * c], G = p[3 * c + 1], B = p[3 * c + 2];
    const auto sum = static_cast<std::int16_t>(R + G + B);
    const auto s64 = static_cast<std::uint16_t>(sum * 64);
    const auto m128 = static_cast<std::int16_t>(std::min(R, std::min(G, B)) * 128);
    // S >= s_min: 3 min < (1 - s_min) sum, strict so that black fails; with s_min = 0 only black fails.
    bool ok = kSmin ? m128 < mulhu(s64, qlo) : sum > 0;
    if constexpr (kSmax) ok &= m128 >= mulhu(s64, qhi);  // S <= s_max: 3 min >= (1 - s_max) sum
    if constexpr (kMode != 0) {
      const auto drb = static_cast<std::uint16_t>(R - B), dgb = static_cast<std::uint16_t>(G - B);
      const auto x0 = static_cast<std::int16_t>(static_cast<std::uint16_t>(r0 * drb + g0 * dgb));
      const auto x1 = static_cast<std::int16_t>(static_cast<std::uint16_t>(r1 * drb + g1 * dgb));
      if constexpr (kMode == 1) ok &= (x0 | x1) >= 0;  // both >= 0
      else ok &= (x0 & x1) >= 0;                      // not both < 0
    }
    out[c] = static_cast<std::uint8_t>(ok);
  }
}
using RowFn = void (*)(const std::uint8_t*, std::uint8_t*, int, std::int16_t, std::int16_t, std::int16_t, std::int16_t, std::uint16_t,
                       std::uint16_t);
// [mode][s_max < 1][s_min > 0]
constexpr RowFn kRows[3][2][2] = {
    {{threshold_row<0, false, false>, threshold_row<0, false, true>}, {threshold_row<0, true, false>, threshold_row<0, true, true>}},
    {{threshold_row<1, false, false>, threshold_row<1, false, true>}, {threshold_row<1, true, false>, threshold_row<1, true, true>}},
    {{threshold_row<2, false, false>, threshold_row<2, false, true>}, {threshold_row<2, true, false>, threshold_row<2, true, true>}}};
}  // namespace

void hue_sat_threshold(const RgbView& img, const PixelWindow& win, const HueSatTest& t, std::span<std::uint8_t> mask, int stride) {
  assert(win.width() <= stride && static_cast<std::size_t>(win.height()) * stride <= mask.size());
  const int w = win.width();
  const detail::ThresholdRowArgs& q = t.q;
  const RowFn row = kRows[q.mode][q.s_hi][q.s_lo];
  for (int r = win.row0; r < win.row1; ++r) {
    const std::uint8_t* p = img.at(win.col0, r);
    std::uint8_t* out = mask.data() + static_cast<std::size_t>(r - win.row0) * stride;
    const int done = detail::threshold_row_simd(p, out, w, q);  // by hand where the CPU has AVX2
    row(p + 3 * done, out + done, w - done, q.r0, q.g0, q.r1, q.g1, q.q_lo, q.q_hi);
  }
}

void hue_gated_saturation(const RgbView& img, const PixelWindow& win, const HueSatTest& t, std::span<std::uint8_t> out, int stride) {
  assert(win.width() <= stride && static_cast<std::size_t>(win.height()) * stride <= out.size());
  const int w = win.width();
  for (int r = win.row0; r < win.row1; ++r) {
    const std::uint8_t* p = img.at(win.col0, r);
    std::uint8_t* o = out.data() + static_cast<std::size_t>(r - win.row0) * stride;
    for (int c = 0; c < w; ++c) {
      const int R = p[3 * c], G = p[3 * c + 1], B = p[3 * c + 2];
      const int sum = R + G + B, m = std::min(R, std::min(G, B));
      const std::uint32_t s8 = 255u - ((static_cast<std::uint32_t>(m) * kRecip765[sum]) >> 16);
      const bool ok = t.hue_ok(R, G, B) && sum > 0;
      o[c] = ok ? static_cast<std::uint8_t>(std::max<std::uint32_t>(1u, s8)) : std::uint8_t{0};
    }
  }
}

void threshold_bytes(std::span<const std::uint8_t> in, int width, int height, int stride, std::uint8_t lo, std::uint8_t hi,
                     std::span<std::uint8_t> mask) {
  assert(static_cast<std::size_t>(height) * stride <= in.size() && static_cast<std::size_t>(height) * stride <= mask.size());
  for (int r = 0; r < height; ++r) {
    const std::uint8_t* a = in.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* m = mask.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c < width; ++c) m[c] = static_cast<std::uint8_t>((a[c] >= lo) & (a[c] <= hi) & (a[c] != 0));
  }
}

namespace {
// (x * 21846) >> 16 == x / 3 for x in 0..765, as a 16-bit high-half multiply (pmulhuw).
GD_VEC_CLONES void intensity_row(const std::uint8_t* __restrict p, std::uint8_t* __restrict o, int w) {
  for (int c = 0; c < w; ++c) {
    const auto sum = static_cast<std::uint16_t>(p[3 * c] + p[3 * c + 1] + p[3 * c + 2]);
    o[c] = static_cast<std::uint8_t>(mulhu(sum, 21846));
  }
}
}  // namespace

void intensity(const RgbView& img, const PixelWindow& win, std::span<std::uint8_t> out, int stride) {
  assert(win.width() <= stride && static_cast<std::size_t>(win.height()) * stride <= out.size());
  for (int r = win.row0; r < win.row1; ++r) intensity_row(img.at(win.col0, r), out.data() + static_cast<std::size_t>(r - win.row0) * stride, win.width());
}

bool learn_hue_sat(std::span<const std::uint8_t> rgb, HueSatRange& out, double margin_deg, double margin_s, double min_colourful_s) {
  const std::size_t n = rgb.size() / 3;
  if (n < 20) return false;
  // Work on a bounded sample so that learning stays allocation-free: every k-th pixel, at most 4096.
  constexpr std::size_t kMax = 4096;
  std::array<double, kMax> hs{}, ss{};
  const std::size_t step = (n + kMax - 1) / kMax;
  std::size_t m = 0;
  double sx = 0, sy = 0;
  for (std::size_t k = 0; k < n && m < kMax; k += step, ++m) {
    double h = 0, s = 0, i = 0;
    rgb_to_hsi(rgb[3 * k], rgb[3 * k + 1], rgb[3 * k + 2], h, s, i);
    hs[m] = h;
    ss[m] = s;
    sx += std::cos(h * kPi / 180);
    sy += std::sin(h * kPi / 180);
  }
  std::sort(ss.begin(), ss.begin() + static_cast<long>(m));
  const double s_lo = ss[m / 100], s_hi = ss[m - 1 - m / 100], s_med = ss[m / 2];
  out.s_min = static_cast<float>(std::max(0.0, s_lo - margin_s));
  out.s_max = static_cast<float>(std::min(1.0, s_hi + margin_s));
  out.any_hue = s_med < min_colourful_s;
  if (!out.any_hue) {
    // Hue deviations from the circular mean; the 1st and 99th percentiles bound the wedge.
    const double mean = std::atan2(sy, sx) * 180 / kPi;
    for (std::size_t k = 0; k < m; ++k) hs[k] = std::remainder(hs[k] - mean, 360.0);
    std::sort(hs.begin(), hs.begin() + static_cast<long>(m));
    const double d_lo = hs[m / 100] - margin_deg, d_hi = hs[m - 1 - m / 100] + margin_deg;
    if (d_hi - d_lo >= 300) {
      out.any_hue = true;
    } else {
      out.h_min_deg = static_cast<float>(std::fmod(mean + d_lo + 720.0, 360.0));
      out.h_max_deg = static_cast<float>(std::fmod(mean + d_hi + 720.0, 360.0));
    }
  }
  if (out.any_hue) { out.h_min_deg = 0; out.h_max_deg = 360; }
  return true;
}

}  // namespace gd::vision
