// The device configuration: the shipped file parses; each kind of bad file is refused whole with a
// message that names the key; the YUYV conversion agrees with OpenCV's (a real peer).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cctype>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "hal/linux/device_config.hpp"
#include "hal/linux/mjpeg_decoder.hpp"
#include "hal/linux/v4l2_camera.hpp"
#include "../test_files.hpp"

namespace gd {
namespace {

std::string shipped_text() {
  std::ifstream in(std::string(GUIDEDOG_SOURCE_DIR) + "/hal/linux/config/device.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(DeviceConfig, TheShippedFileParses) {
  const hal::DeviceConfig c = hal::parse_device_config(shipped_text(), "device.yaml");
  EXPECT_EQ(c.camera.device, "/dev/video0");
  EXPECT_EQ(c.camera.width_px, 1600);
  EXPECT_EQ(c.camera.height_px, 1200);
  EXPECT_EQ(c.base.baud, 9600);
  EXPECT_EQ(c.gpio.buttons[static_cast<int>(hal::Button::stop)].offset, 27);
  EXPECT_TRUE(c.gpio.buttons[static_cast<int>(hal::Button::stop)].active_low);
  EXPECT_EQ(c.gpio.outputs[static_cast<int>(hal::Output::vibration)].offset, 24);
  EXPECT_EQ(c.state_dir, "/var/lib/guidedog");
}

TEST(DeviceConfig, LinesByName) {
  const std::string t = replaced(shipped_text(), "go:     { offset: 17, active_low: true }", "go: { name: handle-go }");
  const hal::DeviceConfig c = hal::parse_device_config(t, "x");
  EXPECT_EQ(c.gpio.buttons[0].name, "handle-go");
  EXPECT_EQ(c.gpio.buttons[0].offset, -1);
}

struct BadCase {
  const char* what;
  const char* from;
  const char* to;
  const char* message;  // a part of the error text
};

class DeviceConfigBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(DeviceConfigBad, IsRefusedNamingTheKey) {
  const BadCase& c = GetParam();
  const std::string text = replaced(shipped_text(), c.from, c.to);
  try {
    (void)hal::parse_device_config(text, "dev.yaml");
    FAIL() << c.what << ": accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.what << ": " << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("dev.yaml: ", 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, DeviceConfigBad,
    ::testing::Values(BadCase{"newer version", "guidedog_device: 1", "guidedog_device: 2", "guidedog_device: version 2"},
                      BadCase{"foreign file", "guidedog_device: 1", "guidedog_route: 1", "guidedog_route: unknown key"},
                      BadCase{"typo", "  fps: 10", "  fsp: 10", "camera.fsp: unknown key"},
                      BadCase{"baud", "baud: 9600", "baud: 9601", "base.baud: 9601"},
                      BadCase{"width", "width_px: 1600", "width_px: 99999", "camera.width_px: 99999 is outside"},
                      BadCase{"type", "height_px: 1200", "height_px: tall", "camera.height_px: wrong type"},
                      BadCase{"pixel format", "pixel_format: auto ", "pixel_format: H264 ", "camera.pixel_format"},
                      BadCase{"exposure", "exposure: auto ", "exposure: magic ", "camera.exposure"},
                      BadCase{"shared line", "buzzer:    { offset: 23 }", "buzzer:    { offset: 27 }", "share offset 27"},
                      BadCase{"offset and name", "buzzer:    { offset: 23 }", "buzzer:    { offset: 23, name: bz }", "exactly one of offset"},
                      BadCase{"missing line", "    vibration: { offset: 24 }\n", "", "gpio.outputs.vibration: missing"},
                      BadCase{"speed", "max_speed_m_s: 0.6", "max_speed_m_s: 3", "base.max_speed_m_s"},
                      BadCase{"relative state dir", "state_dir: /var/lib/guidedog", "state_dir: state", "state_dir: must be an absolute"},
                      BadCase{"not yaml", "camera:\n", "camera: [\n", "not valid YAML"}),
    [](const ::testing::TestParamInfo<BadCase>& i) {
      std::string n = i.param.what;
      for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return n;
    });

TEST(DeviceConfig, TruncatedOrMissingFilesAreRefused) {
  const std::string full = shipped_text();
  // Cut in the gpio section: the lines are missing, and nothing half-read is returned.
  const std::string cut = full.substr(0, full.find("    stop:"));
  EXPECT_THROW((void)hal::parse_device_config(cut, "cut"), std::runtime_error);
  EXPECT_THROW((void)hal::parse_device_config("", "empty"), std::runtime_error);
  try {
    (void)hal::load_device_config(test::temp_path("no_such_device.yaml"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(Yuyv, AgreesWithOpenCv) {
  constexpr int w = 64, h = 8;
  std::mt19937 rng(3);
  std::vector<std::uint8_t> yuyv(static_cast<std::size_t>(w * h * 2));
  for (auto& b : yuyv) b = static_cast<std::uint8_t>(16 + rng() % 220);
  std::vector<std::uint8_t> ours(static_cast<std::size_t>(w * h * 3));
  hal::yuyv_to_rgb24(yuyv.data(), w * 2, w, h, ours.data());
  cv::Mat src(h, w, CV_8UC2, yuyv.data()), ref;
  cv::cvtColor(src, ref, cv::COLOR_YUV2RGB_YUYV);
  int worst = 0;
  for (int i = 0; i < w * h * 3; ++i) worst = std::max(worst, std::abs(int(ours[static_cast<std::size_t>(i)]) - int(ref.data[i])));
  EXPECT_LE(worst, 2);
}

TEST(Mjpeg, DecodesWhatOpenCvEncodedAndRefusesDamage) {
  constexpr int w = 160, h = 120;
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y * 2), static_cast<std::uint8_t>(200 - x));
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95}));
  hal::MjpegDecoder dec;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (int round = 0; round < 2; ++round) {  // the decoder is reused frame after frame
    ASSERT_TRUE(dec.decode(jpeg.data(), jpeg.size(), w, h, rgb.data()));
    double err = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) err += std::abs(int(rgb[static_cast<std::size_t>((y * w + x) * 3 + c)]) - int(bgr.at<cv::Vec3b>(y, x)[2 - c]));
    EXPECT_LT(err / (w * h * 3), 3.0);  // JPEG at quality 95, RGB order
  }
  EXPECT_FALSE(dec.decode(jpeg.data(), jpeg.size(), w * 2, h, rgb.data()));  // another size than configured
  std::vector<std::uint8_t> cut(jpeg.begin(), jpeg.begin() + 40);
  EXPECT_FALSE(dec.decode(cut.data(), cut.size(), w, h, rgb.data()));  // a truncated frame
  std::vector<std::uint8_t> junk(500, 0x5A);
  EXPECT_FALSE(dec.decode(junk.data(), junk.size(), w, h, rgb.data()));
  EXPECT_TRUE(dec.decode(jpeg.data(), jpeg.size(), w, h, rgb.data()));  // and it decodes again after damage
}

TEST(V4l2Camera, AMissingDeviceIsAFaultWithItsName) {
  hal::DeviceConfig::Camera cfg;
  cfg.device = "/dev/no-such-video";
  hal::V4l2Camera cam(cfg);
  EXPECT_EQ(cam.start(), hal::Status::fault);
  EXPECT_NE(cam.last_error().find("/dev/no-such-video: cannot open"), std::string::npos) << cam.last_error();
  hal::FrameView f;
  EXPECT_EQ(cam.acquire(f, 0), hal::Status::fault);  // and it keeps trying, once a second
  cfg.device = "/dev/null";
  hal::V4l2Camera not_v4l2(cfg);
  EXPECT_EQ(not_v4l2.start(), hal::Status::fault);
  EXPECT_NE(not_v4l2.last_error().find("not a V4L2 device"), std::string::npos) << not_v4l2.last_error();
}

}  // namespace
}  // namespace gd
