// Colour in the thesis's HSI space (eq 5.22) and intensity (eq 3.7), as fused integer kernels over a window
// writing into caller-owned masks. Hue thresholds are tested as a wedge in the opponent-colour plane
// (H = atan2(sqrt(3)(G - B), 2R - G - B) is eq 5.22's arccos form), so no pixel needs a division or an atan.
#pragma once
#include <cstdint>
#include <span>

#include "color_threshold_simd.hpp"
#include "ground_matching.hpp"
#include "image_view.hpp"

namespace gd::vision {

// Eq 5.22 in floating point, for tests, learning and the few pixels that need a value: H in [0, 360) deg,
// S and I in [0, 1]. A gray pixel has H = 0.
void rgb_to_hsi(int r, int g, int b, double& h_deg, double& s, double& i);

// Thresholds of §3.5: hue from h_min_deg counter-clockwise to h_max_deg (so 340..20 is the reds), saturation
// in [s_min, s_max]. any_hue skips the hue test (a nearly gray colour has no stable hue).
struct HueSatRange {
  float h_min_deg = 0, h_max_deg = 360;
  float s_min = 0, s_max = 1;
  bool any_hue = true;
};

// The range compiled into integer coefficients once (not per pixel).
struct HueSatTest {
  std::int32_t c0 = 0, s0 = 0, c1 = 0, s1 = 0;  // wedge edges, x1024
  bool wide = false, any_hue = true;            // wide: the wedge spans more than 180 deg
  std::int32_t k_lo = 0, k_hi = 0;              // 1024 (1 - s_min), 1024 (1 - s_max)
  // The same tests for the kernel, every value in 16 bits (16 pixels per AVX2 operation, 8 per NEON one).
  // Hue: the wedge edges as exact integer forms w_r (R - B) + w_g (G - B) = k cross(u, p), with
  // k ~ 64..74 chosen so that |form| <= 255 x 128 for every pixel; the rounding of w_r, w_g moves an
  // edge by at most 0.3 deg (tests/unit: PerceptionKernels.*). Saturation: S >= s_min is
  // 128 min < hi16(64 sum x q_lo), S <= s_max is 128 min >= hi16(64 sum x q_hi), q = 65536 x 2 (1 - s) / 3;
  // the floor puts the boundary within 3 / (128 sum) of the threshold in S.
  // The row kernels' coefficients (q_r0, q_g0, q_r1, q_g1, q_lo, q_hi, the hue mode, s_lo: s_min > 0,
  // s_hi: s_max < 1; without either the test is only "not black"), as both rows take them.
  detail::ThresholdRowArgs q;
  explicit HueSatTest(const HueSatRange& r);
  bool hue_ok(int r, int g, int b) const {
    if (any_hue) return true;
    const int a = 2 * r - g - b, bb = g - b;
    const int x0 = c0 * bb - s0 * a, x1 = s1 * a - c1 * bb;  // cross(u0, p), cross(p, u1)
    const bool in = x0 >= 0 && x1 >= 0;
    return wide ? !(x0 < 0 && x1 < 0) : in;
  }
  bool sat_ok(int r, int g, int b) const {
    const int sum = r + g + b;
    const int m = r < g ? (r < b ? r : b) : (g < b ? g : b);
    return sum > 0 && 3072 * m <= k_lo * sum && 3072 * m >= k_hi * sum;
  }
};

// mask[(row - row0) * stride + (col - col0)] = 1 where the pixel passes both tests, else 0.
void hue_sat_threshold(const RgbView& img, const PixelWindow& win, const HueSatTest& t, std::span<std::uint8_t> mask, int stride);

// For dynamic S_min: the saturation byte (1..255, S x 255) where the hue passes, 0 where it fails or the
// pixel is black. Thresholding these bytes at several S_min costs one compare per pixel each.
void hue_gated_saturation(const RgbView& img, const PixelWindow& win, const HueSatTest& t, std::span<std::uint8_t> out, int stride);
void threshold_bytes(std::span<const std::uint8_t> in, int width, int height, int stride, std::uint8_t lo, std::uint8_t hi,
                     std::span<std::uint8_t> mask);

// Eq 5.22's I = (R + G + B) / 3 over the window, 0..255.
void intensity(const RgbView& img, const PixelWindow& win, std::span<std::uint8_t> out, int stride);

// Learns a colour range from sample pixels (a curb or hydrant region pointed at while teaching): hue
// wedge from the spread of the samples' hue, saturation from their percentiles, widened by margins.
// Below min_colourful_s the hue is left free (gray). Needs at least 20 samples; returns false otherwise.
bool learn_hue_sat(std::span<const std::uint8_t> rgb_samples, HueSatRange& out, double margin_deg = 12.0,
                   double margin_s = 0.02, double min_colourful_s = 0.06);

}  // namespace gd::vision
