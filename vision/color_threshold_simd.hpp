// The fused colour threshold's row kernel written by hand for x86-64's AVX2 (chosen at run time); the
// portable row in color_kernels.cpp does the rest of a row and all of it elsewhere, with the same integers.
#pragma once
#include <cstdint>

namespace gd::vision::detail {

// HueSatTest's 16-bit coefficients and which tests apply (see color_kernels.hpp for their meaning).
struct ThresholdRowArgs {
  std::int16_t r0 = 0, g0 = 0, r1 = 0, g1 = 0;
  std::uint16_t q_lo = 0, q_hi = 0;
  int mode = 0;  // 0 any hue, 1 narrow wedge, 2 wide wedge
  bool s_lo = false, s_hi = false;
};

// Thresholds the whole row and returns w when w >= 32 and the CPU has AVX2; otherwise returns 0 and writes
// nothing (the caller's portable row does it).
int threshold_row_simd(const std::uint8_t* rgb, std::uint8_t* out, int w, const ThresholdRowArgs& a);

// Whether threshold_row_simd does rows on this CPU (for the test that compares it with the portable row).
bool threshold_simd_available();

}  // namespace gd::vision::detail
