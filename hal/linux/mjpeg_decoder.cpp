// libjpeg with an error manager that returns (longjmp) instead of exiting the process on a bad frame.
#include "mjpeg_decoder.hpp"

#include <csetjmp>
#include <cstdio>

#include <jpeglib.h>

namespace gd::hal {

struct MjpegDecoder::Impl {
  struct Error {
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
  };
  jpeg_decompress_struct cinfo{};
  Error err{};
  static void on_error(j_common_ptr c) { std::longjmp(reinterpret_cast<Error*>(c->err)->jump, 1); }
  static void on_message(j_common_ptr) {}  // warnings on a camera's stream are not the operator's business
};

MjpegDecoder::MjpegDecoder() : impl_(std::make_unique<Impl>()) {
  impl_->cinfo.err = jpeg_std_error(&impl_->err.mgr);
  impl_->err.mgr.error_exit = &Impl::on_error;
  impl_->err.mgr.output_message = &Impl::on_message;
  jpeg_create_decompress(&impl_->cinfo);
}

MjpegDecoder::~MjpegDecoder() { jpeg_destroy_decompress(&impl_->cinfo); }

bool MjpegDecoder::decode(const std::uint8_t* jpeg, std::size_t size, int width_px, int height_px, std::uint8_t* rgb) {
  jpeg_decompress_struct& c = impl_->cinfo;
  if (setjmp(impl_->err.jump)) {
    jpeg_abort_decompress(&c);
    return false;
  }
  jpeg_mem_src(&c, jpeg, static_cast<unsigned long>(size));
  if (jpeg_read_header(&c, TRUE) != JPEG_HEADER_OK) {
    jpeg_abort_decompress(&c);
    return false;
  }
  c.out_color_space = JCS_RGB;
  c.dct_method = JDCT_IFAST;
  jpeg_start_decompress(&c);
  if (static_cast<int>(c.output_width) != width_px || static_cast<int>(c.output_height) != height_px || c.output_components != 3) {
    jpeg_abort_decompress(&c);
    return false;
  }
  while (c.output_scanline < c.output_height) {
    JSAMPROW row = rgb + static_cast<std::ptrdiff_t>(c.output_scanline) * width_px * 3;
    jpeg_read_scanlines(&c, &row, 1);
  }
  jpeg_finish_decompress(&c);
  return true;
}

}  // namespace gd::hal
