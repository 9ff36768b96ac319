// Binary morphology (3x3 erosion and dilation) and connected-component labelling with statistics, on
// caller-owned fixed buffers. Masks hold 0 or 1, row-major with a stride.
#pragma once
#include <array>
#include <cstdint>
#include <span>

namespace gd::vision {

// Like cv::erode / cv::dilate with a 3x3 square: outside the mask counts as 1 for erosion, 0 for dilation.
// `tmp` is scratch of the same size. in and out may not alias.
void erode3x3(std::span<const std::uint8_t> in, std::span<std::uint8_t> out, std::span<std::uint8_t> tmp, int width, int height, int stride);
void dilate3x3(std::span<const std::uint8_t> in, std::span<std::uint8_t> out, std::span<std::uint8_t> tmp, int width, int height, int stride);
// Erosion then dilation, in place in `mask` (removes specks and strips thinner than 3 px).
void open3x3(std::span<std::uint8_t> mask, std::span<std::uint8_t> tmp1, std::span<std::uint8_t> tmp2, int width, int height, int stride);

struct ComponentStats {
  std::int32_t area = 0;
  std::int32_t col0 = 0, row0 = 0, col1 = 0, row1 = 0;  // inclusive bounding box, window coordinates
  std::int64_t sum_c = 0, sum_r = 0, sum_cc = 0, sum_rr = 0, sum_cr = 0;
  double mean_col() const { return static_cast<double>(sum_c) / area; }
  double mean_row() const { return static_cast<double>(sum_r) / area; }
  // Covariance of the pixel positions (population).
  void covariance(double& cc, double& rr, double& cr) const;
};

// Run-based 8-connected labelling with union-find: pass 1 finds each row's runs 64 pixels at a time
// (bit masks) and joins them to the touching runs of the row above; pass 2 writes the labels run by run
// and sums each run's statistics in closed form. Labels are 1..count in raster order of first pixel
// (the order cv::connectedComponentsWithStats uses), 0 is background.
class ComponentLabeler {
 public:
  static constexpr int kMaxWidth = 640, kMaxHeight = 480;      // the largest environment window
  static constexpr int kMaxRuns = (kMaxWidth + 1) / 2 * kMaxHeight;  // every other pixel set: never exceeded
  static constexpr int kMaxProvisional = 32768;  // provisional labels per image (a checkerboard needs w*h/4)
  static constexpr int kMaxComponents = 4096;    // final components with statistics
  enum class Status : std::uint8_t { ok, too_many_labels, too_large };
  // labels must hold height * stride entries; width <= kMaxWidth and height <= kMaxHeight.
  Status label(std::span<const std::uint8_t> mask, int width, int height, int stride, std::span<std::uint16_t> labels);
  int count() const { return count_; }
  const ComponentStats& stats(int label) const { return stats_[label]; }
  // The component with the largest area (0 when none).
  int largest() const;

 private:
  struct Run {
    std::uint16_t c0, c1, label;  // inclusive columns; provisional label, then final
  };
  std::uint16_t find(std::uint16_t x);
  std::array<Run, kMaxRuns> runs_{};
  std::array<std::uint32_t, kMaxHeight + 1> row_run_{};  // runs of row r: [row_run_[r], row_run_[r + 1])
  std::array<std::uint16_t, kMaxProvisional> parent_{};
  std::array<std::uint16_t, kMaxProvisional> final_{};
  std::array<ComponentStats, kMaxComponents + 1> stats_{};
  int count_ = 0;
};

}  // namespace gd::vision
