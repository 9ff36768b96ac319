// MJPEG frames (what most USB cameras give at 1600x1200) decoded into the RGB24 the vision wants, with one
// libjpeg decompressor kept for the camera's life. libjpeg allocates its per-image work memory inside the
// library (malloc) for each frame: a camera that offers RGB3 or YUYV at the size is preferred.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>

namespace gd::hal {

class MjpegDecoder {
 public:
  MjpegDecoder();
  ~MjpegDecoder();
  MjpegDecoder(const MjpegDecoder&) = delete;
  MjpegDecoder& operator=(const MjpegDecoder&) = delete;
  // Decodes one frame of exactly width x height into rgb (width*3 bytes per row). False, with nothing
  // promised about rgb, for a corrupt or truncated frame or another size (counted by the caller).
  bool decode(const std::uint8_t* jpeg, std::size_t size, int width_px, int height_px, std::uint8_t* rgb);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gd::hal
