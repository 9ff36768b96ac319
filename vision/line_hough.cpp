// Bearing votes for vertical lines and the plane Hough for space lines.
#include "line_hough.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace gd::vision {
namespace {
constexpr double kPi = 3.14159265358979323846;
// Difference of two quantized bearings, wrapped to (-180, 180] deg.
int dpsi(int a, int b) {
  int d = a - b;
  if (d > 18000) d -= 36000;
  if (d < -18000) d += 36000;
  return d;
}
}  // namespace

int vote_vertical_lines(const VehicleRayTable& rays, Mirror mirror, const PixelWindow& win, std::span<const std::uint8_t> edges,
                        std::span<const std::int16_t> gx, std::span<const std::int16_t> gy, int stride, double psi0,
                        double psi1, double bin_rad, BearingHistogram& h, double min_cos, bool accumulate) {
  if (!accumulate) {
    h.psi0_rad = psi0;
    h.bin_rad = bin_rad;
    h.bins = std::min(BearingHistogram::kBins, static_cast<int>(std::ceil((psi1 - psi0) / bin_rad)));
    std::fill(h.pos.begin(), h.pos.begin() + h.bins, 0);
    std::fill(h.neg.begin(), h.neg.begin() + h.bins, 0);
  }
  const std::uint8_t want = static_cast<std::uint8_t>(mirror);
  const double min_cos2 = min_cos * min_cos;
  int votes = 0;
  for (int r = 1; r + 1 < win.height(); ++r) {
    const int row = win.row0 + r;
    if (row <= 0 || row + 1 >= rays.height_px) continue;
    for (int c = 1; c + 1 < win.width(); ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * stride + c;
      if (!edges[k]) continue;
      const int col = win.col0 + c;
      if (col <= 0 || col + 1 >= rays.width_px) continue;
      const int i = rays.index(col, row);
      if (rays.mirror[i] != want || rays.mirror[i - 1] != want || rays.mirror[i + 1] != want ||
          rays.mirror[i - rays.width_px] != want || rays.mirror[i + rays.width_px] != want)
        continue;
      // Gradient of psi over the image: a vertical line's image runs along psi = const.
      const double pc = dpsi(rays.psi_q[i + 1], rays.psi_q[i - 1]), pr = dpsi(rays.psi_q[i + rays.width_px], rays.psi_q[i - rays.width_px]);
      const double ex = gx[k], ey = gy[k];
      const double dot = ex * pc + ey * pr, n2 = (ex * ex + ey * ey) * (pc * pc + pr * pr);
      if (n2 <= 0 || dot * dot < min_cos2 * n2) continue;
      const double psi = rays.psi_rad(i);
      const double u = std::remainder(psi - psi0, 2 * kPi) / bin_rad;
      if (u < 0 || u >= h.bins) continue;
      const int bin = static_cast<int>(u);
      if (dot > 0) ++h.pos[bin]; else ++h.neg[bin];
      ++votes;
    }
  }
  return votes;
}

int SpaceLineHough::vote(const VehicleRayTable& rays, Mirror mirror, const PixelWindow& win, std::span<const std::uint8_t> edges, int stride) {
  // cos/sin of each phi bin centre, once per call (kPhiBins doubles on the stack).
  std::array<double, kPhiBins> cp{}, sp{};
  for (int p = 0; p < kPhiBins; ++p) {
    const double phi = (p + 0.5) * kPi / kPhiBins;
    cp[p] = std::cos(phi);
    sp[p] = std::sin(phi);
  }
  const std::uint8_t want = static_cast<std::uint8_t>(mirror);
  int used = 0;
  for (int r = 0; r < win.height(); ++r) {
    for (int c = 0; c < win.width(); ++c) {
      if (!edges[static_cast<std::size_t>(r) * stride + c]) continue;
      const int i = rays.index(win.col0 + c, win.row0 + r);
      if (rays.mirror[i] != want) continue;
      const double eps = rays.eps_rad(i), psi = rays.psi_rad(i);
      const double dx = std::cos(eps) * std::cos(psi), dy = std::cos(eps) * std::sin(psi), dz = std::sin(eps);
      for (int p = 0; p < kPhiBins; ++p) {
        // n . d = 0  =>  beta = atan2(-(cos p dx + sin p dy), dz), folded into [-90, 90].
        double beta = std::atan2(-(cp[p] * dx + sp[p] * dy), dz);
        if (beta > kPi / 2) beta -= kPi;
        if (beta < -kPi / 2) beta += kPi;
        const int b = std::clamp(static_cast<int>((beta + kPi / 2) / kPi * kBetaBins), 0, kBetaBins - 1);
        std::uint16_t& a = acc[static_cast<std::size_t>(p) * kBetaBins + b];
        if (a < 0xFFFF) ++a;
      }
      ++used;
    }
  }
  return used;
}

SpaceLineHough::Peak SpaceLineHough::best() const {
  Peak pk;
  std::size_t arg = 0;
  for (std::size_t k = 0; k < acc.size(); ++k)
    if (acc[k] > acc[arg]) arg = k;
  pk.votes = acc[arg];
  const int p = static_cast<int>(arg / kBetaBins), b = static_cast<int>(arg % kBetaBins);
  pk.phi_rad = (p + 0.5) * kPi / kPhiBins;
  pk.beta_rad = (b + 0.5) * kPi / kBetaBins - kPi / 2;
  pk.normal_v = {std::cos(pk.beta_rad) * std::cos(pk.phi_rad), std::cos(pk.beta_rad) * std::sin(pk.phi_rad), std::sin(pk.beta_rad)};
  return pk;
}

}  // namespace gd::vision
