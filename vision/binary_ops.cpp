// Separable 3x3 morphology and two-pass union-find labelling.
#include "binary_ops.hpp"

#include <algorithm>
#include <cassert>

namespace gd::vision {

void ComponentStats::covariance(double& cc, double& rr, double& cr) const {
  const double n = area, mc = sum_c / n, mr = sum_r / n;
  cc = sum_cc / n - mc * mc;
  rr = sum_rr / n - mr * mr;
  cr = sum_cr / n - mc * mr;
}

namespace {
// Horizontal then vertical 3-tap AND (erode) or OR (dilate); border value `edge`.
template <bool kAnd>
void morph(std::span<const std::uint8_t> in, std::span<std::uint8_t> out, std::span<std::uint8_t> tmp, int w, int h, int stride) {
  assert(static_cast<std::size_t>(h) * stride <= in.size() && out.size() >= in.size() && tmp.size() >= in.size());
  const std::uint8_t edge = kAnd ? 1 : 0;
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* a = in.data() + static_cast<std::size_t>(r) * stride;
    std::uint8_t* t = tmp.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c < w; ++c) {
      const std::uint8_t l = c > 0 ? a[c - 1] : edge, m = a[c], rr = c + 1 < w ? a[c + 1] : edge;
      t[c] = kAnd ? (l & m & rr) : (l | m | rr);
    }
  }
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* up = r > 0 ? tmp.data() + static_cast<std::size_t>(r - 1) * stride : nullptr;
    const std::uint8_t* mid = tmp.data() + static_cast<std::size_t>(r) * stride;
    const std::uint8_t* dn = r + 1 < h ? tmp.data() + static_cast<std::size_t>(r + 1) * stride : nullptr;
    std::uint8_t* o = out.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c < w; ++c) {
      const std::uint8_t u = up ? up[c] : edge, d = dn ? dn[c] : edge;
      o[c] = kAnd ? (u & mid[c] & d) : (u | mid[c] | d);
    }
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

ComponentLabeler::Status ComponentLabeler::label(std::span<const std::uint8_t> mask, int w, int h, int stride, std::span<std::uint16_t> labels) {
  assert(static_cast<std::size_t>(h) * stride <= mask.size() && labels.size() >= static_cast<std::size_t>(h) * stride);
  count_ = 0;
  int next = 1;
  parent_[0] = 0;
  // Pass 1: provisional labels from the four already visited neighbours (W, NW, N, NE).
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* m = mask.data() + static_cast<std::size_t>(r) * stride;
    std::uint16_t* l = labels.data() + static_cast<std::size_t>(r) * stride;
    const std::uint16_t* lu = r > 0 ? l - stride : nullptr;
    for (int c = 0; c < w; ++c) {
      if (!m[c]) { l[c] = 0; continue; }
      std::uint16_t best = 0;
      std::uint16_t nb[4] = {c > 0 ? l[c - 1] : std::uint16_t{0}, lu && c > 0 ? lu[c - 1] : std::uint16_t{0},
                             lu ? lu[c] : std::uint16_t{0}, lu && c + 1 < w ? lu[c + 1] : std::uint16_t{0}};
      for (std::uint16_t v : nb) {
        if (!v) continue;
        const std::uint16_t root = find(v);
        if (!best) { best = root; continue; }
        if (root != best) {
          const std::uint16_t lo = std::min(root, best), hi = std::max(root, best);
          parent_[hi] = lo;
          best = lo;
        }
      }
      if (!best) {
        if (next >= kMaxProvisional) return Status::too_many_labels;
        parent_[next] = static_cast<std::uint16_t>(next);
        best = static_cast<std::uint16_t>(next++);
      }
      l[c] = best;
    }
  }
  // Final labels in order of each root's first pixel: roots have the smallest provisional id of their set,
  // and provisional ids grow in raster order of first pixels.
  for (int i = 1; i < next; ++i) {
    const std::uint16_t root = find(static_cast<std::uint16_t>(i));
    if (root == i) {
      if (count_ >= kMaxComponents) return Status::too_many_labels;
      final_[i] = static_cast<std::uint16_t>(++count_);
      stats_[count_] = ComponentStats{};
      stats_[count_].col0 = stats_[count_].row0 = 1 << 30;
      stats_[count_].col1 = stats_[count_].row1 = -1;
    } else {
      final_[i] = final_[root];
    }
  }
  // Pass 2: relabel and accumulate statistics.
  for (int r = 0; r < h; ++r) {
    std::uint16_t* l = labels.data() + static_cast<std::size_t>(r) * stride;
    for (int c = 0; c < w; ++c) {
      if (!l[c]) continue;
      const std::uint16_t f = final_[l[c]];
      l[c] = f;
      ComponentStats& s = stats_[f];
      ++s.area;
      s.col0 = std::min(s.col0, c); s.col1 = std::max(s.col1, c);
      s.row0 = std::min(s.row0, r); s.row1 = std::max(s.row1, r);
      s.sum_c += c; s.sum_r += r;
      s.sum_cc += static_cast<std::int64_t>(c) * c; s.sum_rr += static_cast<std::int64_t>(r) * r;
      s.sum_cr += static_cast<std::int64_t>(c) * r;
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
