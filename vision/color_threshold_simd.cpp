// AVX2 row kernel of the fused colour threshold: 32 pixels per step, bit-identical to the portable row.
//
// Why by hand: the compiler's loop deinterleaves RGB with 36 shuffles and ors, widens with cross-lane
// moves and spills its constants (over 150 instructions per 32 pixels, read off objdump). Here each
// 128-bit lane takes 16 pixels (9 in-lane shuffles for the three channels) and the bytes are widened as
// even and odd pixels (an and, a shift: no shuffle), whose results go back into their bytes by a shift
// and an or: 72 instructions per 32 pixels for a narrow wedge with S >= s_min.
#include "color_threshold_simd.hpp"

#if defined(__x86_64__)
#include <immintrin.h>

#include <array>

namespace gd::vision::detail {
namespace {

// pshufb masks: channel ch of pixel j (0..15 of a lane) is byte 3j + ch of the lane's 48 bytes, which lie
// in source vector (3j + ch) / 16; every other byte of the mask is 0x80 (zero).
struct Masks {
  alignas(32) std::array<std::array<std::array<std::uint8_t, 32>, 3>, 3> m{};  // [channel][source]
};
constexpr Masks make_masks() {
  Masks k{};
  for (int ch = 0; ch < 3; ++ch)
    for (int src = 0; src < 3; ++src)
      for (int j = 0; j < 16; ++j) {
        const int byte = 3 * j + ch;
        const auto v = static_cast<std::uint8_t>(byte / 16 == src ? byte % 16 : 0x80);
        k.m[ch][src][j] = v;
        k.m[ch][src][16 + j] = v;
      }
  return k;
}
constexpr Masks kMasks = make_masks();

#define GD_AVX2 __attribute__((target("avx2")))

GD_AVX2 inline __m256i load_mask(int ch, int src) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(kMasks.m[ch][src].data())); }

GD_AVX2 inline __m256i lanes(const std::uint8_t* lo, const std::uint8_t* hi) {
  return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(lo))),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(hi)), 1);
}

// Sign bit set where the pixels (one 16-bit lane each) pass, as the portable row decides.
template <int kMode, bool kSmax, bool kSmin>
GD_AVX2 inline __m256i passes(__m256i R, __m256i G, __m256i B, __m256i mn, __m256i qlo, __m256i qhi, __m256i r0, __m256i g0, __m256i r1,
                              __m256i g1) {
  const __m256i sum = _mm256_add_epi16(_mm256_add_epi16(R, G), B);
  __m256i ok;
  [[maybe_unused]] __m256i s64, m128;
  if constexpr (kSmin || kSmax) s64 = _mm256_slli_epi16(sum, 6), m128 = _mm256_slli_epi16(mn, 7);
  if constexpr (kSmin) ok = _mm256_cmpgt_epi16(_mm256_mulhi_epu16(s64, qlo), m128);
  else ok = _mm256_cmpgt_epi16(sum, _mm256_setzero_si256());
  if constexpr (kSmax) ok = _mm256_andnot_si256(_mm256_cmpgt_epi16(_mm256_mulhi_epu16(s64, qhi), m128), ok);
  if constexpr (kMode != 0) {
    const __m256i drb = _mm256_sub_epi16(R, B), dgb = _mm256_sub_epi16(G, B);
    const __m256i x0 = _mm256_add_epi16(_mm256_mullo_epi16(drb, r0), _mm256_mullo_epi16(dgb, g0));
    const __m256i x1 = _mm256_add_epi16(_mm256_mullo_epi16(drb, r1), _mm256_mullo_epi16(dgb, g1));
    ok = _mm256_andnot_si256(kMode == 1 ? _mm256_or_si256(x0, x1) : _mm256_and_si256(x0, x1), ok);
  }
  return ok;
}

template <int kMode, bool kSmax, bool kSmin>
GD_AVX2 int row(const std::uint8_t* p, std::uint8_t* out, int w, const ThresholdRowArgs& a) {
  const __m256i qlo = _mm256_set1_epi16(static_cast<std::int16_t>(a.q_lo)), qhi = _mm256_set1_epi16(static_cast<std::int16_t>(a.q_hi));
  const __m256i r0 = _mm256_set1_epi16(a.r0), g0 = _mm256_set1_epi16(a.g0), r1 = _mm256_set1_epi16(a.r1), g1 = _mm256_set1_epi16(a.g1);
  const __m256i low8 = _mm256_set1_epi16(0x00ff);
  const __m256i mR0 = load_mask(0, 0), mR1 = load_mask(0, 1), mR2 = load_mask(0, 2);
  const __m256i mG0 = load_mask(1, 0), mG1 = load_mask(1, 1), mG2 = load_mask(1, 2);
  const __m256i mB0 = load_mask(2, 0), mB1 = load_mask(2, 1), mB2 = load_mask(2, 2);
  // 32 pixels a step; a row's last, partial step is done as the 32 pixels ending at the row's end (the
  // overlap is decided twice, identically), so that no pixel of a row of >= 32 is left to scalar code.
  auto step = [&](int c) GD_AVX2 {
    const std::uint8_t* q = p + 3 * c;
    // Lane 0 holds pixels c..c+15 (bytes 0..47), lane 1 pixels c+16..c+31 (bytes 48..95).
    const __m256i v0 = lanes(q, q + 48), v1 = lanes(q + 16, q + 64), v2 = lanes(q + 32, q + 80);
    const __m256i R = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(v0, mR0), _mm256_shuffle_epi8(v1, mR1)), _mm256_shuffle_epi8(v2, mR2));
    const __m256i G = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(v0, mG0), _mm256_shuffle_epi8(v1, mG1)), _mm256_shuffle_epi8(v2, mG2));
    const __m256i B = _mm256_or_si256(_mm256_or_si256(_mm256_shuffle_epi8(v0, mB0), _mm256_shuffle_epi8(v1, mB1)), _mm256_shuffle_epi8(v2, mB2));
    const __m256i mn = _mm256_min_epu8(R, _mm256_min_epu8(G, B));
    // Even pixels in the low bytes of the 16-bit lanes, odd ones in the high bytes.
    const __m256i pe = passes<kMode, kSmax, kSmin>(_mm256_and_si256(R, low8), _mm256_and_si256(G, low8), _mm256_and_si256(B, low8),
                                                  _mm256_and_si256(mn, low8), qlo, qhi, r0, g0, r1, g1);
    const __m256i po = passes<kMode, kSmax, kSmin>(_mm256_srli_epi16(R, 8), _mm256_srli_epi16(G, 8), _mm256_srli_epi16(B, 8),
                                                  _mm256_srli_epi16(mn, 8), qlo, qhi, r0, g0, r1, g1);
    const __m256i ok = _mm256_or_si256(_mm256_srli_epi16(pe, 15), _mm256_slli_epi16(_mm256_srli_epi16(po, 15), 8));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + c), ok);
  };
  int c = 0;
  for (; c + 32 <= w; c += 32) step(c);
  if (c < w) step(w - 32);
  return w;
}

using RowFn = int (*)(const std::uint8_t*, std::uint8_t*, int, const ThresholdRowArgs&);
// [mode][s_max < 1][s_min > 0]
constexpr RowFn kRows[3][2][2] = {{{row<0, false, false>, row<0, false, true>}, {row<0, true, false>, row<0, true, true>}},
                                  {{row<1, false, false>, row<1, false, true>}, {row<1, true, false>, row<1, true, true>}},
                                  {{row<2, false, false>, row<2, false, true>}, {row<2, true, false>, row<2, true, true>}}};
}  // namespace

bool threshold_simd_available() {
  static const bool kHasAvx2 = __builtin_cpu_supports("avx2");
  return kHasAvx2;
}

int threshold_row_simd(const std::uint8_t* rgb, std::uint8_t* out, int w, const ThresholdRowArgs& a) {
  if (w < 32 || !threshold_simd_available()) return 0;
  return kRows[a.mode][a.s_hi][a.s_lo](rgb, out, w, a);
}

}  // namespace gd::vision::detail

#else

namespace gd::vision::detail {
int threshold_row_simd(const std::uint8_t*, std::uint8_t*, int, const ThresholdRowArgs&) { return 0; }
bool threshold_simd_available() { return false; }
}  // namespace gd::vision::detail

#endif
