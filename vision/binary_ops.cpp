// Separable 3x3 morphology and run-based union-find labelling.
#include "binary_ops.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace gd::vision {

void ComponentStats::covariance(double& cc, double& rr, double& cr) const {
  const double n = area, mc = sum_c / n, mr = sum_r / n;
  cc = sum_cc / n - mc * mc;
  rr = sum_rr / n - mr * mr;
  cr = sum_cr / n - mc * mr;
}

namespace {
// Horizontal then vertical 3-tap AND (erode) or OR (dilate); border value `edge`. The borders are
// done apart so that the inner loops are straight byte loops the compiler vectorizes.
template <bool kAnd>
void morph(std::span<const std::uint8_t> in, std::span<std::uint8_t> out, std::span<std::uint8_t> tmp, int w, int h, int stride) {
  assert(static_cast<std::size_t>(h) * stride <= in.size() && out.size() >= in.size() && tmp.size() >= in.size());
  const std::uint8_t edge = kAnd ? 1 : 0;
  const auto op = [](std::uint8_t x, std::uint8_t y, std::uint8_t z) -> std::uint8_t { return kAnd ? (x & y & z) : (x | y | z); };
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* a = in.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* t = tmp.data() + static_cast<std::size_t>(r) * stride;
    if (w == 1) { t[0] = op(edge, a[0], edge); continue; }
    t[0] = op(edge, a[0], a[1]);
    for (int c = 1; c + 1 < w; ++c) t[c] = op(a[c - 1], a[c], a[c + 1]);
    t[w - 1] = op(a[w - 2], a[w - 1], edge);
  }
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* mid = tmp.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* o = out.data() + static_cast<std::size_t>(r) * stride;
    if (r == 0 || r + 1 == h) {
      const std::uint8_t* other = h == 1 ? nullptr : (r == 0 ? mid + stride : mid - stride);
      for (int c = 0; c < w; ++c) o[c] = op(edge, mid[c], other ? other[c] : edge);
      continue;
    }
    const std::uint8_t* up = mid - stride;
    const std::uint8_t* dn = mid + stride;
    for (int c = 0; c < w; ++c) o[c] = op(up[c], mid[c], dn[c]);
  }
}
}  // namespace

void erode3x3(std::span<const std::uint8_t> in, std::span<std::uint8_t> out, std::span<std::uint8_t> tmp, int w, int h, int stride) {
  morph<true>(in, out, tmp, w, h, stride);
}
void dilate3x3(std::span<const std::uint8_t> in, std::span<std::uint8_t> out, std::span<std::uint8_t> tmp, int w, int h, int stride) {
  morph<false>(in, out, tmp, w, h, stride);
}
void open3x3(std::span<std::uint8_t> mask, std::span<std::uint8_t> t1, std::span<std::uint8_t> t2, int w, int h, int stride) {
  erode3x3(mask, t1, t2, w, h, stride);
  dilate3x3(t1, mask, t2, w, h, stride);
}

std::uint16_t ComponentLabeler::find(std::uint16_t x) {
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];  // path halving
    x = parent_[x];
  }
  return x;
}

namespace {
constexpr int kWords = (ComponentLabeler::kMaxWidth + 63) / 64;

// Bit c of the row's words is set where mask byte c is non-zero; bits at and beyond w are clear.
// x86-64 gathers 16 bytes per movemask; elsewhere eight per multiply (the portable form, also aarch64's).
void row_bits(const std::uint8_t* m, int w, std::uint64_t* words, int n_words) {
  for (int k = 0; k < n_words; ++k) words[k] = 0;
  int c = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  for (; c + 16 <= w; c += 16) {
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(m + c));
    const auto bits = static_cast<std::uint64_t>(~_mm_movemask_epi8(_mm_cmpeq_epi8(x, zero)) & 0xFFFF);
    words[c / 64] |= bits << (c % 64);
  }
#endif
  for (; c + 8 <= w; c += 8) {
    std::uint64_t x;
    std::memcpy(&x, m + c, 8);
    // High bit of each non-zero byte, then the eight high bits gathered into one byte (no carries:
    // every product lands on its own bit).
    const std::uint64_t hi = (((x & 0x7F7F7F7F7F7F7F7FULL) + 0x7F7F7F7F7F7F7F7FULL) | x) & 0x8080808080808080ULL;
    words[c / 64] |= (((hi >> 7) * 0x0102040810204080ULL) >> 56) << (c % 64);
  }
  for (; c < w; ++c)
    if (m[c]) words[c / 64] |= std::uint64_t{1} << (c % 64);
}

// Prefix sums of x and x^2 over the columns: a run's sums are two differences (x in [a, b] is
// kSum1[b + 1] - kSum1[a]).
struct PrefixSums {
  std::array<std::int64_t, ComponentLabeler::kMaxWidth + 1> s1{}, s2{};
  constexpr PrefixSums() {
    for (int x = 0; x < ComponentLabeler::kMaxWidth; ++x) {
      s1[x + 1] = s1[x] + x;
      s2[x + 1] = s2[x] + static_cast<std::int64_t>(x) * x;
    }
  }
};
constexpr PrefixSums kPrefix{};
constexpr ComponentStats kEmptyStats = [] {
  ComponentStats s{};
  s.col0 = s.row0 = 1 << 30;
  s.col1 = s.row1 = -1;
  return s;
}();
}  // namespace

ComponentLabeler::Status ComponentLabeler::label(std::span<const std::uint8_t> mask, int w, int h, int stride, std::span<std::uint16_t> labels) {
  assert(static_cast<std::size_t>(h) * stride <= mask.size() && labels.size() >= static_cast<std::size_t>(h) * stride);
  count_ = 0;
  if (w > kMaxWidth || h > kMaxHeight) return Status::too_large;
  int next = 1;
  std::uint32_t n_runs = 0;
  std::array<std::uint64_t, kWords> words{};
  // Pass 1: runs, each joined to the runs above it that touch it (8-connected: overlapping columns
  // widened by one on each side). A run takes the root of the first such run; a new label only when none.
  const int n_words = (w + 63) / 64;
  for (int r = 0; r < h; ++r) {
    row_bits(mask.data() + static_cast<std::size_t>(r) * stride, w, words.data(), n_words);
    row_run_[r] = n_runs;
    std::uint32_t up = r > 0 ? row_run_[r - 1] : 0;
    const std::uint32_t up_end = r > 0 ? row_run_[r] : 0;
    // One run [c, e]: joined to the touching runs above, or a new provisional label.
    auto emit = [&](int c, int e) {
      assert(n_runs < static_cast<std::uint32_t>(kMaxRuns));
      std::uint16_t best = 0;
      while (up < up_end && runs_[up].c1 + 1 < c) ++up;  // runs above that end left of this one
      for (std::uint32_t k = up; k < up_end && runs_[k].c0 <= e + 1; ++k) {
        const std::uint16_t root = find(runs_[k].label);
        if (!best) { best = root; continue; }
        if (root != best) {
          const std::uint16_t lo = std::min(root, best), hi = std::max(root, best);
          parent_[hi] = lo;  // the smaller id stays the root: it is the set's first pixel
          best = lo;
        }
      }
      if (!best) {
        if (next >= kMaxProvisional) return false;
        parent_[next] = static_cast<std::uint16_t>(next);
        best = static_cast<std::uint16_t>(next++);
      }
      runs_[n_runs++] = Run{static_cast<std::uint16_t>(c), static_cast<std::uint16_t>(e), best};
      return true;
    };
    // Runs from each word's start bits (set, left neighbour clear) and end bits (set, right neighbour
    // clear), the neighbours across word boundaries included. Within a word they alternate; a run that
    // began in an earlier word ends at the word's first end bit.
    int open = -1;  // start column of a run still open at the end of the previous word
    for (int k = 0; k < n_words; ++k) {
      const std::uint64_t v = words[k];
      const std::uint64_t left_in = k > 0 ? words[k - 1] >> 63 : 0;
      const std::uint64_t right_in = k + 1 < n_words ? words[k + 1] << 63 : 0;
      std::uint64_t starts = v & ~((v << 1) | left_in), ends = v & ~((v >> 1) | right_in);
      if (open >= 0 && ends) {
        if (!emit(open, k * 64 + std::countr_zero(ends))) return Status::too_many_labels;
        ends &= ends - 1;
        open = -1;
      }
      while (starts) {
        const int c = k * 64 + std::countr_zero(starts);
        starts &= starts - 1;
        if (!ends) { open = c; break; }
        if (!emit(c, k * 64 + std::countr_zero(ends))) return Status::too_many_labels;
        ends &= ends - 1;
      }
    }
    assert(open < 0);  // bits beyond w are clear, so the last run ended
  }
  row_run_[h] = n_runs;
  // Final labels in order of each root's first pixel: roots have the smallest provisional id of their set,
  // and provisional ids grow in raster order of first pixels.
  for (int i = 1; i < next; ++i) {
    const std::uint16_t root = find(static_cast<std::uint16_t>(i));
    if (root == i) {
      if (count_ >= kMaxComponents) return Status::too_many_labels;
      final_[i] = static_cast<std::uint16_t>(++count_);
      stats_[count_] = kEmptyStats;
    } else {
      final_[i] = final_[root];
    }
  }
  // Pass 2: the row cleared, each run's label written and its sums added.
  for (int r = 0; r < h; ++r) {
    std::uint16_t* l = labels.data() + static_cast<std::size_t>(r) * stride;
    std::memset(l, 0, static_cast<std::size_t>(w) * sizeof(std::uint16_t));
    const std::int64_t rr = static_cast<std::int64_t>(r) * r;
    for (std::uint32_t k = row_run_[r]; k < row_run_[r + 1]; ++k) {
      const Run& run = runs_[k];
      const std::uint16_t f = final_[run.label];
      // Four labels per 64-bit store (runs are often long), then the rest one by one.
      const std::uint64_t four = f * 0x0001000100010001ULL;
      int c = run.c0;
      for (; c + 3 <= run.c1; c += 4) std::memcpy(l + c, &four, sizeof four);
      for (; c <= run.c1; ++c) l[c] = f;
      ComponentStats& s = stats_[f];
      const std::int64_t n = run.c1 - run.c0 + 1, sc = kPrefix.s1[run.c1 + 1] - kPrefix.s1[run.c0];
      s.area += static_cast<std::int32_t>(n);
      s.col0 = std::min<std::int32_t>(s.col0, run.c0);
      s.col1 = std::max<std::int32_t>(s.col1, run.c1);
      s.row0 = std::min(s.row0, r);
      s.row1 = r;  // rows are visited in order
      s.sum_c += sc;
      s.sum_r += n * r;
      s.sum_cc += kPrefix.s2[run.c1 + 1] - kPrefix.s2[run.c0];
      s.sum_rr += n * rr;
      s.sum_cr += sc * r;
    }
  }
  return Status::ok;
}

int ComponentLabeler::largest() const {
  int best = 0;
  for (int i = 1; i <= count_; ++i)
    if (!best || stats_[i].area > stats_[best].area) best = i;
  return best;
}

}  // namespace gd::vision
