// The obstacle detector's top-edge triangulation (see obstacle_triangulate.hpp).
#include "obstacle_triangulate.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace gd::vision {
namespace {

// Samples along the radial line either side of the start pixel, 1 px apart: Mirror A's step lies above
// its lowest seed by the parallax band (B's ray through the seed's ground point meets the top there: up
// to about 50 px for a top 0.5 m up 1 m ahead); Mirror B's, at B's match of that seed, within a few.
constexpr int kHalfA = 56, kHalfB = 40, kMaxSamples = 2 * std::max(kHalfA, kHalfB) + 1;
// A plateau: kPlateau samples beyond kSkip next to the step (B's coarser pixels blur one sample).
constexpr int kSkip = 1, kPlateau = 3, kReach = kSkip + kPlateau;
constexpr int kMaxCandidates = 12;
// How far (samples) a step may lie on the wrong side of A's start and from B's start.
constexpr double kStartSlack = 3, kStartSlackB = 6;
// Two rays of one point pass within this of each other (the radial line is the epipolar line up to the
// calibration's error).
constexpr double kMaxGapM = 0.03;

struct Profile {
  std::array<float, kMaxSamples> in{}, eps{}, psi{};
  std::array<bool, kMaxSamples> ok{};
  int n = 0;
  bool rising = true;  // elevation grows with the sample index
};

float intensity_at(const RgbView& img, double x, double y) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  const double fx = x - ix, fy = y - iy;
  const auto in = [&](int c, int r) {
    const std::uint8_t* q = img.at(c, r);
    return static_cast<double>(q[0] + q[1] + q[2]) / 3.0;
  };
  return static_cast<float>((1 - fy) * ((1 - fx) * in(ix, iy) + fx * in(ix + 1, iy)) + fy * ((1 - fx) * in(ix, iy + 1) + fx * in(ix + 1, iy + 1)));
}

// The profile through (col, row) along the direction from the image of the optical axis; samples off
// the image or off the mirror are marked, not taken.
void sample(const RgbView& img, const VehicleRayTable& rays, Mirror m, int col, int row, int half, Profile& pr) {
  const double ux0 = col - rays.center_col_px, uy0 = row - rays.center_row_px, len = std::hypot(ux0, uy0);
  pr.n = 0;
  if (len < 1) return;
  const double ux = ux0 / len, uy = uy0 / len;
  pr.n = 2 * half + 1;
  int first = -1, last = -1;
  for (int k = 0; k < pr.n; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    const double x = col + (k - half) * ux, y = row + (k - half) * uy;
    const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
    pr.ok[sk] = ix >= 0 && iy >= 0 && ix + 1 < img.width_px && iy + 1 < img.height_px && ix + 1 < rays.width_px && iy + 1 < rays.height_px;
    // The ray bilinearly between the four pixels' (a pixel's own ray is its centre's: rounding to it
    // moves Mirror B's view by up to half a pixel, 8 cm of range at 2 m), all four of the mirror.
    const int i00 = pr.ok[sk] ? rays.index(ix, iy) : 0;
    const int q[4] = {i00, i00 + 1, i00 + rays.width_px, i00 + rays.width_px + 1};
    for (const int i : q) pr.ok[sk] = pr.ok[sk] && rays.mirror[static_cast<std::size_t>(i)] == static_cast<std::uint8_t>(m);
    if (!pr.ok[sk]) continue;
    const double fx = x - ix, fy = y - iy, wq[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
    double eps = 0, psi = 0;
    for (int j = 0; j < 4; ++j) eps += wq[j] * rays.eps_rad(q[j]), psi += wq[j] * rays.psi_rad(q[j]);
    pr.in[sk] = intensity_at(img, x, y);
    pr.eps[sk] = static_cast<float>(eps);
    pr.psi[sk] = static_cast<float>(psi);
    if (first < 0) first = k;
    last = k;
  }
  if (first < 0 || last - first < 2 * kReach) { pr.n = 0; return; }
  pr.rising = pr.eps[static_cast<std::size_t>(last)] > pr.eps[static_cast<std::size_t>(first)];
}

struct Step {
  float step = 0, hi = 0, lo = 0;  // toward higher elevation: hi - lo
  double eps = 0, psi = 0;         // the ray at the step, interpolated between samples
  double pos = 0;                  // the step's place, in samples
};

// The step at sample k: the plateaus either side, higher elevation minus lower; false without room.
bool step_at(const Profile& pr, int k, float& hi, float& lo) {
  if (k - kReach < 0 || k + kReach >= pr.n) return false;
  float a = 0, b = 0;  // below and above in sample index
  for (int j = kSkip + 1; j <= kReach; ++j) {
    if (!pr.ok[static_cast<std::size_t>(k - j)] || !pr.ok[static_cast<std::size_t>(k + j)]) return false;
    a += pr.in[static_cast<std::size_t>(k - j)];
    b += pr.in[static_cast<std::size_t>(k + j)];
  }
  a /= kPlateau, b /= kPlateau;
  hi = pr.rising ? b : a;
  lo = pr.rising ? a : b;
  return pr.ok[static_cast<std::size_t>(k)];
}

// Local maxima of |step| at least min_abs, the strongest first, at most kMaxCandidates.
int steps_of(const Profile& pr, float min_abs, std::array<Step, kMaxCandidates>& out) {
  std::array<float, kMaxSamples> s{};
  std::array<bool, kMaxSamples> has{};
  std::array<float, kMaxSamples> hi{}, lo{};
  for (int k = 0; k < pr.n; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    has[sk] = step_at(pr, k, hi[sk], lo[sk]);
    s[sk] = has[sk] ? std::abs(hi[sk] - lo[sk]) : 0.0f;
  }
  int n = 0;
  for (int k = 1; k + 1 < pr.n; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    if (!has[sk] || s[sk] < min_abs || s[sk] < s[sk - 1] || s[sk] < s[sk + 1]) continue;
    // The step's place: where the profile crosses the middle of its two plateaus, between the samples
    // (a sharp step gives |step| a flat top kSkip samples wide, so its maximum does not place it; B's
    // samples are a pixel apart, about 0.6 deg, 6 cm of range at 1 m).
    const float mid = 0.5f * (hi[sk] + lo[sk]);
    double pos = -1;
    for (int d = 0; d <= kReach && pos < 0; ++d)
      for (const int j : {k - d, k + d - 1}) {
        if (j < 0 || j + 1 >= pr.n || !pr.ok[static_cast<std::size_t>(j)] || !pr.ok[static_cast<std::size_t>(j + 1)]) continue;
        const float a0 = pr.in[static_cast<std::size_t>(j)] - mid, a1 = pr.in[static_cast<std::size_t>(j + 1)] - mid;
        if ((a0 <= 0) == (a1 <= 0) && a0 != 0) continue;
        pos = j + (a0 == a1 ? 0.0 : static_cast<double>(a0 / (a0 - a1)));
        break;
      }
    if (pos < 0) continue;
    // One step, one candidate: the flat top's other maxima land on the same crossing.
    bool dup = false;
    for (int m2 = 0; m2 < n; ++m2)
      if (std::abs(out[static_cast<std::size_t>(m2)].pos - pos) < 1.5 && (out[static_cast<std::size_t>(m2)].step > 0) == (hi[sk] > lo[sk])) dup = true;
    if (dup) continue;
    const int j0 = static_cast<int>(std::floor(pos));
    const double f = pos - j0;
    const auto s0 = static_cast<std::size_t>(j0), s1 = static_cast<std::size_t>(std::min(j0 + 1, pr.n - 1));
    const double eps = pr.eps[s0] + f * (pr.eps[s1] - pr.eps[s0]), psi = pr.psi[s0] + f * (pr.psi[s1] - pr.psi[s0]);
    Step st{hi[sk] - lo[sk], hi[sk], lo[sk], eps, psi, pos};
    if (n < kMaxCandidates) {
      out[static_cast<std::size_t>(n++)] = st;
    } else {
      auto weakest = std::min_element(out.begin(), out.end(), [](const Step& x, const Step& y) { return std::abs(x.step) < std::abs(y.step); });
      if (std::abs(st.step) > std::abs(weakest->step)) *weakest = st;
    }
  }
  return n;
}

}  // namespace

bool triangulate_step(const RgbView& img, const VehicleRayTable& rays, int a_col, int a_row, int b_col, int b_row, double min_h_m, double max_h_m,
                      double max_range_m, TriangulatedStep& out) {
  Profile pa, pb;
  sample(img, rays, Mirror::a, a_col, a_row, kHalfA, pa);
  sample(img, rays, Mirror::b, b_col, b_row, kHalfB, pb);
  if (pa.n == 0 || pb.n == 0) return false;
  // A step worth placing: 8 % of the brighter side, at least 12 levels (the ground's grain stays below).
  constexpr float kMinStep = 12.0f, kMinRel = 0.08f;
  std::array<Step, kMaxCandidates> sa{}, sb{};
  const int na = steps_of(pa, kMinStep, sa);
  if (na == 0) return false;
  const int nb = steps_of(pb, 0.5f * kMinStep, sb);
  const Eigen::Vector3d& fa = rays.focus_v[static_cast<int>(Mirror::a)];
  const Eigen::Vector3d& fb = rays.focus_v[static_cast<int>(Mirror::b)];
  const auto dir = [](double eps, double psi) { return Eigen::Vector3d{std::cos(eps) * std::cos(psi), std::cos(eps) * std::sin(psi), std::sin(eps)}; };
  bool found = false;
  float best_cost = 0;
  for (int i = 0; i < na; ++i) {
    const Step& a = sa[static_cast<std::size_t>(i)];
    const float mag = std::abs(a.step);
    if (mag < kMinRel * std::max(a.hi, a.lo)) continue;
    // A's step lies above its start (the lowest seed): the seeds below a raised edge are the band where
    // B's ray through their ground point meets the top; a step below is on the ground or the face.
    if ((pa.rising ? a.pos - kHalfA : kHalfA - a.pos) < -kStartSlack) continue;
    const Eigen::Vector3d u = dir(a.eps, a.psi);
    for (int j = 0; j < nb; ++j) {
      const Step& b = sb[static_cast<std::size_t>(j)];
      // ... and B's at B's start: that band ends where B's ray through the lowest seed's ground point
      // meets the edge.
      if (std::abs(b.pos - kHalfB) > kStartSlackB) continue;
      // The same two surfaces either side: the same sign, and the plateaus within 30 % of the step
      // together (the two mirrors see them under one exposure).
      if ((a.step > 0) != (b.step > 0) || std::abs(b.step) < 0.5f * mag) continue;
      if (std::abs(a.hi - b.hi) + std::abs(a.lo - b.lo) > 0.3f * mag) continue;
      // The two rays' closest points (they lie in one plane with the optical axis, which is slanted,
      // so the bearing differs between the mirrors); the midpoint is the step's place.
      const Eigen::Vector3d v = dir(b.eps, b.psi), w0 = fa - fb;
      const double bb = u.dot(v), den = 1.0 - bb * bb;
      if (den < 1e-9) continue;
      const double d = u.dot(w0), e = v.dot(w0);
      const double s_a = (bb * e - d) / den, t_b = (e - bb * d) / den;
      if (s_a <= 0 || t_b <= 0) continue;
      const Eigen::Vector3d pa_v = fa + s_a * u, pb_v = fb + t_b * v;
      if ((pa_v - pb_v).norm() > kMaxGapM) continue;
      const Eigen::Vector3d p_v = 0.5 * (pa_v + pb_v);
      const double range = std::hypot(p_v.x() - fa.x(), p_v.y() - fa.y());
      if (range > max_range_m || p_v.z() < min_h_m || p_v.z() > max_h_m) continue;
      // Of several raised steps the nearest: the top's near edge stands over the face's foot, a far edge
      // behind it (and a nearer place is the safe error).
      // The best match of the plateaus; of equal ones the nearer (the safe error).
      const float cost = std::abs(a.hi - b.hi) + std::abs(a.lo - b.lo);
      if (!found || cost < best_cost - 1.0f || (cost <= best_cost + 1.0f && range < out.range_m)) {
        out = {range, p_v.z(), a.step, p_v};
        best_cost = std::min(best_cost, cost);
      }
      found = true;
    }
  }
  return found;
}

}  // namespace gd::vision
