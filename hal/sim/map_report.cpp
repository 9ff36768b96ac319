// Map drawing with OpenCV: scene layout, trajectories in the GCS, and a CSV of the ground truth.
#include "map_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "sim_dog.hpp"

namespace gd::sim {

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.heading_rad), s = std::sin(a.heading_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m, std::remainder(a.heading_rad + b.heading_rad, 2 * M_PI)};
}

namespace {
cv::Scalar bgr(const Rgb& c) { return {std::min(255.0, c.b * 330.0), std::min(255.0, c.g * 330.0), std::min(255.0, c.r * 330.0)}; }
}  // namespace

MapCanvas draw_scene(const World& world) {
  MapCanvas m;
  const Scene& sc = world.scene();
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& p : sc.sidewalk.centerline_gcs) { x0 = std::min(x0, p.x); y0 = std::min(y0, p.y); x1 = std::max(x1, p.x); y1 = std::max(y1, p.y); }
  x0 -= 6; y0 -= 6; x1 += 6; y1 += 6;
  const double scale = std::min(25.0, 2400.0 / std::max(x1 - x0, y1 - y0));  // px per metre
  const int W = static_cast<int>((x1 - x0) * scale), H = static_cast<int>((y1 - y0) * scale) + 60;
  m.x0 = x0; m.y1 = y1; m.scale = scale;
  m.img = cv::Mat(H, W, CV_8UC3, bgr(sc.verge_color));
  cv::Mat& img = m.img;
  auto px = [&](double x, double y) { return m.px(x, y); };
  auto quad = [&](const Vec2& a, const Vec2& b, double l0, double l1, const cv::Scalar& col) {
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy), nx = -dy / len, ny = dx / len;
    const std::vector<cv::Point> q = {px(a.x + nx * l0, a.y + ny * l0), px(b.x + nx * l0, b.y + ny * l0),
                                      px(b.x + nx * l1, b.y + ny * l1), px(a.x + nx * l1, a.y + ny * l1)};
    cv::fillConvexPoly(img, q, col, cv::LINE_AA);
  };
  const auto& cl = sc.sidewalk.centerline_gcs;
  const double hw = 0.5 * sc.sidewalk.width_m, side = sc.sidewalk.curb_side;
  for (std::size_t i = 1; i < cl.size(); ++i) quad(cl[i - 1], cl[i], side * (hw + sc.curb.width_m), side * (hw + 9), bgr(sc.road_color));
  for (std::size_t i = 1; i < cl.size(); ++i) quad(cl[i - 1], cl[i], -hw, hw, bgr(sc.sidewalk.color));
  for (const auto& p : world.prims()) {
    const ObjectInfo& oi = world.objects()[p.object_id];
    if (oi.cls == ObjectClass::robot || oi.cls == ObjectClass::pedestrian) continue;
    const cv::Scalar col = bgr(p.albedo);
    if (p.kind == PrimKind::box) {
      cv::Point2f c(static_cast<float>((p.cx - x0) * scale), static_cast<float>((y1 - p.cy) * scale));
      cv::RotatedRect rr(c, cv::Size2f(static_cast<float>(2 * p.hx * scale), static_cast<float>(2 * p.hy * scale)),
                         static_cast<float>(-std::atan2(p.sin_yaw, p.cos_yaw) * 180 / M_PI));
      cv::Point2f v[4];
      rr.points(v);
      std::vector<cv::Point> pts(v, v + 4);
      cv::fillConvexPoly(img, pts, col, cv::LINE_AA);
    } else {
      cv::circle(img, px(p.cx, p.cy), std::max(2, static_cast<int>(p.r * scale)), col, cv::FILLED, cv::LINE_AA);
    }
  }
  for (const auto& mk : sc.markings) cv::line(img, px(mk.a_gcs.x, mk.a_gcs.y), px(mk.b_gcs.x, mk.b_gcs.y), bgr(mk.color), std::max(1, static_cast<int>(mk.width_m * scale)));
  for (const auto& pd : sc.pedestrians)
    for (std::size_t i = 1; i < pd.path_gcs.size(); ++i)
      cv::line(img, px(pd.path_gcs[i - 1].x, pd.path_gcs[i - 1].y), px(pd.path_gcs[i].x, pd.path_gcs[i].y), bgr(pd.color), 1, cv::LINE_AA);

  return m;
}

void write_map_report(const std::string& out_dir, const World& world, const std::vector<TruthSample>& truth,
                      std::span<const hal::TrackPoint> track) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const Scene& sc = world.scene();
  MapCanvas m = draw_scene(world);
  cv::Mat& img = m.img;
  const int W = img.cols, H = img.rows;
  const double scale = m.scale;
  auto px = [&](double x, double y) { return m.px(x, y); };
  // Trajectories: truth (green), the robot's odometry (red), the firmware's odometry track (blue dots).
  const Pose2 start = sc.start_pose;
  auto polyline = [&](const std::vector<cv::Point>& pts, const cv::Scalar& col, int th) {
    if (pts.size() > 1) cv::polylines(img, pts, false, col, th, cv::LINE_AA);
  };
  std::vector<cv::Point> tp, op, fp;
  for (const auto& s : truth) {
    tp.push_back(px(s.true_pose.x_m, s.true_pose.y_m));
    const Pose2 o = compose(start, s.robot_odometry);
    op.push_back(px(o.x_m, o.y_m));
  }
  for (const auto& t : track) {
    const Pose2 o = compose(start, {t.odometry.x_m, t.odometry.y_m, t.odometry.heading_rad});
    fp.push_back(px(o.x_m, o.y_m));
  }
  polyline(tp, {40, 200, 40}, 2);
  polyline(op, {40, 40, 230}, 2);
  for (std::size_t i = 0; i < fp.size(); i += 10) cv::circle(img, fp[i], 2, {230, 120, 20}, cv::FILLED);
  if (!truth.empty()) cv::circle(img, tp.front(), 6, {255, 255, 255}, 2);
  const std::uint32_t collisions = truth.empty() ? 0 : truth.back().collisions;
  cv::rectangle(img, cv::Point(0, H - 60), cv::Point(W, H), {30, 30, 30}, cv::FILLED);
  cv::putText(img, "green: true path   red: robot odometry   blue dots: firmware odometry (SIPs)", {10, H - 36},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, {240, 240, 240}, 1, cv::LINE_AA);
  char line[256];
  std::snprintf(line, sizeof line, "scene %s   %.0f px/m   collisions %u", sc.name.c_str(), scale, collisions);
  cv::putText(img, line, {10, H - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {240, 240, 240}, 1, cv::LINE_AA);
  const std::string png = (fs::path(out_dir) / "map.png").string();
  if (!cv::imwrite(png, img)) throw std::runtime_error(png + ": cannot write the map drawing");

  if (!truth.empty()) {
    // What happened, from the simulator's side (the firmware never sees these numbers).
    const TruthSample& e = truth.back();
    const Pose2 o = compose(start, e.robot_odometry);
    double travelled = 0;
    for (std::size_t i = 1; i < truth.size(); ++i)
      travelled += std::hypot(truth[i].true_pose.x_m - truth[i - 1].true_pose.x_m, truth[i].true_pose.y_m - truth[i - 1].true_pose.y_m);
    double s_m = 0, lat_m = 0;
    world.route_coords(e.true_pose.x_m, e.true_pose.y_m, s_m, lat_m);
    std::printf("sim truth: travelled %.1f m in %.1f s; end at (%.2f, %.2f) m, %.1f m along the route, %.2f m %s of its centre line\n",
                travelled, e.t_us * 1e-6, e.true_pose.x_m, e.true_pose.y_m, s_m, std::abs(lat_m), lat_m >= 0 ? "left" : "right");
    std::printf("sim truth: odometry says (%.2f, %.2f) m, %.1f deg: drift %.2f m and %.2f deg; %u collisions\n", o.x_m, o.y_m,
                o.heading_rad * 180 / M_PI, std::hypot(o.x_m - e.true_pose.x_m, o.y_m - e.true_pose.y_m),
                std::remainder(o.heading_rad - e.true_pose.heading_rad, 2 * M_PI) * 180 / M_PI, e.collisions);
  }
  const fs::path csv = fs::path(out_dir) / "truth.csv";
  std::ofstream f(csv);
  if (!f) throw std::runtime_error(csv.string() + ": cannot write");
  f << "t_s,true_x_m,true_y_m,true_heading_rad,odo_x_m,odo_y_m,odo_heading_rad,collisions\n";
  for (const auto& s : truth) {
    const Pose2 o = compose(start, s.robot_odometry);
    f << s.t_us * 1e-6 << ',' << s.true_pose.x_m << ',' << s.true_pose.y_m << ',' << s.true_pose.heading_rad << ',' << o.x_m << ','
      << o.y_m << ',' << o.heading_rad << ',' << s.collisions << '\n';
  }
}

}  // namespace gd::sim
