// The calibration file: versioned JSON with a checksum, written atomically (the previous file kept as .prev);
// a corrupt, truncated, foreign or newer file is refused whole with a reason.
#pragma once
#include <string>

#include "pano_calibration.hpp"

namespace gd::vision {

constexpr int kCalibrationFileVersion = 1;
constexpr const char* kCalibrationFormat = "guidedog-pano-calibration";

struct FileStatus {
  bool ok = false;
  std::string reason;  // "<path>: <what is wrong>"
};

// Writes `cal` to `path` through `path.tmp` (fsync, then rename); an existing file becomes `path.prev`.
// On failure nothing at `path` has changed.
FileStatus save_calibration(const std::string& path, const PanoCalibration& cal);
// Fills `out` only when the whole file is valid; otherwise `out` is untouched.
FileStatus load_calibration(const std::string& path, PanoCalibration& out);
// At start-up: `path`, or if it is refused, the previous version `path.prev` that the last save kept.
// `reason` says what was refused and what is in use; ok is false only when neither file is valid.
FileStatus load_calibration_or_previous(const std::string& path, PanoCalibration& out);

}  // namespace gd::vision
