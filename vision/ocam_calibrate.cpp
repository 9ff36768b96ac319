// OCamCalib-style calibration: per-view linear pose (up to the 4 sign choices), joint linear polynomial,
// centre grid search on the linear solution's reprojection error, then LM with a block Jacobian.
#include "ocam_calibrate.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace gd::vision {
namespace {

Eigen::Matrix3d rotation(const Eigen::Vector3d& r) {
  const double a = r.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, r / a).toRotationMatrix();
}
Eigen::Vector3d rvec_of(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

struct LinearPose {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;  // t3 filled by the joint solve
};

// Candidates for (r1, r2, t1, t2) of one view from x My - y Mx = 0 (the third row of the cross product).
std::vector<LinearPose> pose_candidates(const BoardView& v, double xc, double yc) {
  const int n = static_cast<int>(v.pixel.size());
  Eigen::MatrixXd M(n, 6);
  for (int j = 0; j < n; ++j) {
    const double x = v.pixel[j].x() - xc, y = v.pixel[j].y() - yc, X = v.board_mm[j].x(), Y = v.board_mm[j].y();
    M.row(j) << -y * X, -y * Y, x * X, x * Y, -y, x;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(5);
  const double r11 = h(0), r12 = h(1), r21 = h(2), r22 = h(3), t1 = h(4), t2 = h(5);
  const double A = r11 * r12 + r21 * r22, B = r11 * r11 + r21 * r21, C = r12 * r12 + r22 * r22;
  const double s = 0.5 * ((C - B) + std::sqrt((C - B) * (C - B) + 4 * A * A));  // r31^2
  std::vector<LinearPose> out;
  for (double sign31 : {1.0, -1.0}) {
    double r31 = sign31 * std::sqrt(std::max(0.0, s)), r32;
    if (std::abs(r31) > 1e-12) r32 = -A / r31;
    else r32 = sign31 * std::sqrt(std::max(0.0, B - C));
    const double lam = 1.0 / std::sqrt(B + r31 * r31);
    for (double sl : {1.0, -1.0}) {
      const double l = sl * lam;
      Eigen::Vector3d c1(r11 * l, r21 * l, r31 * l), c2(r12 * l, r22 * l, r32 * l);
      LinearPose p;
      p.R.col(0) = c1;
      p.R.col(1) = c2;
      p.R.col(2) = c1.cross(c2);
      p.t = {t1 * l, t2 * l, 0};
      out.push_back(p);
    }
  }
  return out;
}

// Joint linear solve for a0, a2..aN and every view's t3, given r1, r2, t1, t2 of each view.
bool solve_intrinsics(std::span<const BoardView> views, std::vector<LinearPose>& poses, double xc, double yc, int degree, double scale,
                      OcamModel& m) {
  int rows = 0;
  for (const auto& v : views) rows += 2 * static_cast<int>(v.pixel.size());
  const int np = degree;  // a0, a2..aN
  const int nv = static_cast<int>(views.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, np + nv);
  Eigen::VectorXd b(rows);
  int r = 0;
  for (int i = 0; i < nv; ++i) {
    const BoardView& v = views[i];
    const Eigen::Matrix3d& R = poses[i].R;
    for (std::size_t j = 0; j < v.pixel.size(); ++j) {
      const double x = v.pixel[j].x() - xc, y = v.pixel[j].y() - yc, X = v.board_mm[j].x(), Y = v.board_mm[j].y();
      const double rho = std::hypot(x, y) / scale;
      const double Mx = R(0, 0) * X + R(0, 1) * Y + poses[i].t.x(), My = R(1, 0) * X + R(1, 1) * Y + poses[i].t.y();
      const double E = R(2, 0) * X + R(2, 1) * Y;
      // f in scaled rho: sum b_k rho'^k, columns k = 0, 2, 3, ..., N.
      double pw[OcamModel::kMaxDegree + 1];
      pw[0] = 1;
      for (int k = 1; k <= degree; ++k) pw[k] = pw[k - 1] * rho;
      int col = 0;
      for (int k = 0; k <= degree; ++k) {
        if (k == 1) continue;
        A(r, col) = -My * pw[k];
        A(r + 1, col) = Mx * pw[k];
        ++col;
      }
      A(r, np + i) = y;
      A(r + 1, np + i) = -x;
      b(r) = -y * E;
      b(r + 1) = x * E;
      r += 2;
    }
  }
  const Eigen::VectorXd sol = A.colPivHouseholderQr().solve(b);
  if (!sol.allFinite()) return false;
  m.degree = degree;
  m.a.fill(0);
  int col = 0;
  for (int k = 0; k <= degree; ++k) {
    if (k == 1) continue;
    m.a[k] = sol(col++) / std::pow(scale, k);
  }
  m.center_row_px = xc;
  m.center_col_px = yc;
  m.c = 1; m.d = 0; m.e = 0;
  for (int i = 0; i < nv; ++i) poses[i].t.z() = sol(np + i);
  return true;
}

double total_rms(const OcamModel& m, std::span<const BoardPose> poses, std::span<const BoardView> views, std::vector<double>* per_view = nullptr) {
  double ss = 0;
  int n = 0;
  if (per_view) per_view->clear();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const double r = view_rms(m, poses[i], views[i]);
    if (per_view) per_view->push_back(r);
    ss += r * r * static_cast<double>(views[i].pixel.size());
    n += static_cast<int>(views[i].pixel.size());
  }
  return std::sqrt(ss / std::max(1, n));
}

// Linear calibration for a given centre; picks each view's sign choice by its own reprojection error.
bool linear_calibration(std::span<const BoardView> views, double xc, double yc, int degree, int w, int h, OcamModel& m,
                        std::vector<BoardPose>& poses, double& rms) {
  const double scale = 0.5 * std::hypot(w, h);
  std::vector<LinearPose> chosen;
  for (const BoardView& v : views) {
    double best = std::numeric_limits<double>::infinity();
    LinearPose best_p{};
    for (const LinearPose& cand : pose_candidates(v, xc, yc)) {
      std::vector<LinearPose> one{cand};
      OcamModel mm;
      mm.width_px = w;
      mm.height_px = h;
      if (!solve_intrinsics({&v, 1}, one, xc, yc, degree, scale, mm)) continue;
      BoardPose bp{rvec_of(one[0].R), one[0].t};
      const double e = view_rms(mm, bp, v);
      if (e < best) { best = e; best_p = one[0]; }
    }
    if (!std::isfinite(best)) return false;
    chosen.push_back(best_p);
  }
  m.width_px = w;
  m.height_px = h;
  if (!solve_intrinsics(views, chosen, xc, yc, degree, scale, m)) return false;
  poses.clear();
  for (const LinearPose& p : chosen) poses.push_back({rvec_of(p.R), p.t});
  rms = total_rms(m, poses, views);
  return std::isfinite(rms);
}

// Parameter vector: [xc, yc, c, s, unused, b0, b2..bN, (rvec, t) per view]; d = e = s; b_k = a_k scale^k.
constexpr int kIntr = 5;
int n_poly(int degree) { return degree; }

void unpack(const Eigen::VectorXd& p, int degree, double scale, OcamModel& m, std::vector<BoardPose>& poses) {
  m.center_row_px = p(0);
  m.center_col_px = p(1);
  // The model is symmetric about the axis, so an image rotation is absorbed by rotating every pose: the
  // antisymmetric part of [c d; e 1] is a gauge freedom. Fix it at zero: d = e = p(3) + p(4) (p(4) held at 0).
  m.c = p(2);
  m.d = p(3);
  m.e = p(3);
  m.a.fill(0);
  int k = kIntr;
  for (int q = 0; q <= degree; ++q) {
    if (q == 1) continue;
    m.a[q] = p(k++) / std::pow(scale, q);
  }
  for (auto& ps : poses) {
    ps.rvec = p.segment<3>(k);
    ps.t_mm = p.segment<3>(k + 3);
    k += 6;
  }
}

void residuals_view(const OcamModel& m, const BoardPose& pose, const BoardView& v, double* out) {
  const Eigen::Matrix3d R = rotation(pose.rvec);
  for (std::size_t j = 0; j < v.pixel.size(); ++j) {
    const Eigen::Vector3d M = R * Eigen::Vector3d(v.board_mm[j].x(), v.board_mm[j].y(), 0) + pose.t_mm;
    double row = 0, col = 0;
    if (!m.world_to_cam(M, row, col)) { row = v.pixel[j].x() + 1e3; col = v.pixel[j].y() + 1e3; }
    out[2 * j] = row - v.pixel[j].x();
    out[2 * j + 1] = col - v.pixel[j].y();
  }
}

}  // namespace

double view_rms(const OcamModel& m, const BoardPose& pose, const BoardView& v) {
  std::vector<double> r(2 * v.pixel.size());
  residuals_view(m, pose, v, r.data());
  double ss = 0;
  for (double x : r) ss += x * x;
  return std::sqrt(ss / static_cast<double>(v.pixel.size()));
}

OcamCalibration calibrate_ocam(std::span<const BoardView> views, int w, int h, int degree) {
  OcamCalibration out;
  if (degree < 2 || degree > OcamModel::kMaxDegree) { out.reason = "polynomial degree must be in [2, 6]"; return out; }
  if (views.size() < 2) { out.reason = "at least 2 board views are needed, " + std::to_string(views.size()) + " usable"; return out; }
  for (const auto& v : views)
    if (v.pixel.size() < 6 || v.pixel.size() != v.board_mm.size()) { out.reason = v.name + ": fewer than 6 corners or a size mismatch"; return out; }
  // 1. Centre: coarse-to-fine search on the linear solution's reprojection error.
  double best_x = 0.5 * (h - 1), best_y = 0.5 * (w - 1), best = std::numeric_limits<double>::infinity();
  OcamModel m;
  std::vector<BoardPose> poses;
  for (double step : {16.0, 4.0, 1.0, 0.25}) {
    const double cx0 = best_x, cy0 = best_y;
    for (int i = -4; i <= 4; ++i)
      for (int j = -4; j <= 4; ++j) {
        OcamModel mm;
        std::vector<BoardPose> pp;
        double rms = 0;
        if (linear_calibration(views, cx0 + i * step, cy0 + j * step, degree, w, h, mm, pp, rms) && rms < best) {
          best = rms;
          best_x = cx0 + i * step;
          best_y = cy0 + j * step;
          m = mm;
          poses = pp;
        }
      }
  }
  if (!std::isfinite(best)) { out.reason = "the linear estimate failed for every image centre tried"; return out; }
  // 2. Levenberg-Marquardt on everything.
  const double scale = 0.5 * std::hypot(w, h);
  const int nv = static_cast<int>(views.size());
  const int np = kIntr + n_poly(degree) + 6 * nv;
  Eigen::VectorXd p(np);
  p(0) = m.center_row_px; p(1) = m.center_col_px; p(2) = 1; p(3) = 0; p(4) = 0;
  {
    int k = kIntr;
    for (int q = 0; q <= degree; ++q) {
      if (q == 1) continue;
      p(k++) = m.a[q] * std::pow(scale, q);
    }
    for (const auto& ps : poses) { p.segment<3>(k) = ps.rvec; p.segment<3>(k + 3) = ps.t_mm; k += 6; }
  }
  std::vector<int> offset(nv + 1, 0);
  for (int i = 0; i < nv; ++i) offset[i + 1] = offset[i] + 2 * static_cast<int>(views[i].pixel.size());
  const int nr = offset[nv];
  auto eval = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r) {
    OcamModel mm = m;
    std::vector<BoardPose> pp(nv);
    unpack(q, degree, scale, mm, pp);
    r.resize(nr);
    for (int i = 0; i < nv; ++i) residuals_view(mm, pp[i], views[i], r.data() + offset[i]);
  };
  Eigen::VectorXd r;
  eval(p, r);
  double cost = r.squaredNorm(), lambda = 1e-3;
  const int n_intr = kIntr + n_poly(degree);
  int it = 0;
  for (; it < 100; ++it) {
    // Jacobian: intrinsic columns touch every residual, each view's pose columns only its own rows.
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nr, np);
    for (int k = 0; k < np; ++k) {
      if (k == 4) continue;  // the fixed gauge parameter (see unpack)
      const double hstep = 1e-6 * std::max(1.0, std::abs(p(k)));
      Eigen::VectorXd q = p;
      q(k) += hstep;
      if (k < n_intr) {
        Eigen::VectorXd rq;
        eval(q, rq);
        J.col(k) = (rq - r) / hstep;
      } else {
        const int i = (k - n_intr) / 6;
        OcamModel mm = m;
        std::vector<BoardPose> pp(nv);
        unpack(q, degree, scale, mm, pp);
        std::vector<double> rv(offset[i + 1] - offset[i]);
        residuals_view(mm, pp[i], views[i], rv.data());
        for (int row = 0; row < static_cast<int>(rv.size()); ++row) J(offset[i] + row, k) = (rv[row] - r(offset[i] + row)) / hstep;
      }
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd Aug = JtJ;
      Aug.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-9);
      const Eigen::VectorXd step = Aug.ldlt().solve(-g);
      Eigen::VectorXd q = p + step, rq;
      eval(q, rq);
      const double c2 = rq.squaredNorm();
      if (c2 < cost) {
        const double rel = (cost - c2) / cost;
        p = q; r = rq; cost = c2;
        lambda = std::max(1e-9, lambda * 0.3);
        improved = true;
        if (rel < 1e-10) it = 1000;  // converged
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  out.iterations = std::min(it, 100);
  out.poses.resize(nv);
  unpack(p, degree, scale, m, out.poses);
  // (a, R, t) and (-a, D R D, D t) with D = diag(1, 1, -1) project identically (the board is planar);
  // report OCamCalib's choice, a0 < 0.
  if (m.a[0] > 0) {
    const Eigen::Matrix3d D = Eigen::Vector3d(1, 1, -1).asDiagonal();
    for (auto& a : m.a) a = -a;
    for (auto& ps : out.poses) {
      ps.rvec = rvec_of(D * rotation(ps.rvec) * D);
      ps.t_mm = D * ps.t_mm;
    }
  }
  m.width_px = w;
  m.height_px = h;
  out.model = m;
  out.rms_px = total_rms(m, out.poses, views, &out.view_rms_px);
  out.ok = std::isfinite(out.rms_px);
  if (!out.ok) out.reason = "the refinement diverged";
  return out;
}

}  // namespace gd::vision
