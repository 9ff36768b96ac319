// Device configuration: strict YAML reading (unknown keys are typos and refused), ranges checked per key.
#include "device_config.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

namespace gd::hal {

const char* to_string(ExposureControl c) {
  switch (c) {
    case ExposureControl::automatic: return "auto";
    case ExposureControl::exposure_absolute: return "exposure_absolute";
    case ExposureControl::gain: return "gain";
    case ExposureControl::brightness: return "brightness";
  }
  return "?";
}

namespace {

struct Reader {
  std::string origin;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(origin + ": " + key + ": " + what);
  }
  void only(const YAML::Node& map, const std::string& where, std::initializer_list<const char*> keys) const {
    if (!map.IsMap()) fail(where.empty() ? "(top)" : where, "must be a mapping");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      bool known = false;
      for (const char* want : keys) known = known || k == want;
      if (!known) fail(where.empty() ? k : where + "." + k, "unknown key (a typo?)");
    }
  }
  YAML::Node section(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) fail(where.empty() ? key : where + "." + key, "missing");
    return n;
  }
  template <class T>
  void get(const YAML::Node& map, const char* key, const std::string& where, T& out) const {
    const YAML::Node n = map[key];
    if (!n) return;  // keep the default
    try {
      out = n.as<T>();
    } catch (const YAML::Exception&) {
      fail(where + "." + key, "wrong type (\"" + (n.IsScalar() ? n.Scalar() : std::string("...")) + "\")");
    }
  }
  template <class T>
  void range(const std::string& key, T v, T lo, T hi) const {
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << v << " is outside [" << lo << ", " << hi << "]";
      fail(key, s.str());
    }
  }
  GpioLine line(const YAML::Node& map, const char* key, const std::string& where) const {
    const std::string k = where + "." + key;
    const YAML::Node n = section(map, key, where);
    only(n, k, {"offset", "name", "active_low"});
    GpioLine l;
    get(n, "offset", k, l.offset);
    get(n, "name", k, l.name);
    get(n, "active_low", k, l.active_low);
    if ((l.offset >= 0) == !l.name.empty()) fail(k, "give exactly one of offset (>= 0) or name");
    if (n["offset"]) range(k + ".offset", l.offset, 0, 1023);
    return l;
  }
};

}  // namespace

DeviceConfig parse_device_config(const std::string& yaml_text, const std::string& origin) {
  Reader r{origin};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    r.fail("(file)", std::string("not valid YAML: ") + e.what());
  }
  if (!root || root.IsNull()) r.fail("(file)", "empty");
  r.only(root, "", {"guidedog_device", "camera", "base", "gpio", "state_dir"});
  const YAML::Node ver = root["guidedog_device"];
  if (!ver) r.fail("guidedog_device", "missing: not a guide dog device file");
  int version = 0;
  r.get(root, "guidedog_device", "", version);
  if (version != DeviceConfig::kVersion)
    r.fail("guidedog_device", "version " + std::to_string(version) + ", this firmware reads version " + std::to_string(DeviceConfig::kVersion));

  DeviceConfig c;
  {
    const YAML::Node n = r.section(root, "camera", "");
    r.only(n, "camera", {"device", "width_px", "height_px", "pixel_format", "input", "fps", "exposure",
                         "exposure_latency_frames", "buffers", "mount_height_m", "slant_deg"});
    auto& k = c.camera;
    r.get(n, "device", "camera", k.device);
    r.get(n, "width_px", "camera", k.width_px);
    r.get(n, "height_px", "camera", k.height_px);
    r.get(n, "pixel_format", "camera", k.pixel_format);
    r.get(n, "input", "camera", k.input);
    r.get(n, "fps", "camera", k.fps);
    std::string exp = "auto";
    r.get(n, "exposure", "camera", exp);
    r.get(n, "exposure_latency_frames", "camera", k.exposure_latency_frames);
    r.get(n, "buffers", "camera", k.buffers);
    r.get(n, "mount_height_m", "camera", k.mount_height_m);
    r.get(n, "slant_deg", "camera", k.slant_deg);
    if (k.device.empty()) r.fail("camera.device", "empty");
    r.range("camera.width_px", k.width_px, 160, 4096);
    r.range("camera.height_px", k.height_px, 120, 4096);
    if (k.pixel_format != "auto" && k.pixel_format != "RGB3" && k.pixel_format != "YUYV" && k.pixel_format != "MJPG")
      r.fail("camera.pixel_format", "\"" + k.pixel_format + "\": auto, RGB3, YUYV or MJPG");
    r.range("camera.input", k.input, -1, 63);
    r.range("camera.fps", k.fps, 1.0, 120.0);
    if (exp == "auto") k.exposure = ExposureControl::automatic;
    else if (exp == "exposure_absolute") k.exposure = ExposureControl::exposure_absolute;
    else if (exp == "gain") k.exposure = ExposureControl::gain;
    else if (exp == "brightness") k.exposure = ExposureControl::brightness;
    else r.fail("camera.exposure", "\"" + exp + "\": auto, exposure_absolute, gain or brightness");
    r.range("camera.exposure_latency_frames", k.exposure_latency_frames, 0, 10);
    r.range("camera.buffers", k.buffers, 2, 8);
    r.range("camera.mount_height_m", k.mount_height_m, 0.3, 2.0);
    r.range("camera.slant_deg", k.slant_deg, 0.0, 90.0);
  }
  {
    const YAML::Node n = r.section(root, "base", "");
    r.only(n, "base", {"port", "baud", "max_speed_m_s", "max_turn_deg_s"});
    r.get(n, "port", "base", c.base.port);
    r.get(n, "baud", "base", c.base.baud);
    r.get(n, "max_speed_m_s", "base", c.base.max_speed_m_s);
    r.get(n, "max_turn_deg_s", "base", c.base.max_turn_deg_s);
    if (c.base.port.empty()) r.fail("base.port", "empty");
    const int b = c.base.baud;
    if (b != 9600 && b != 19200 && b != 38400 && b != 57600 && b != 115200)
      r.fail("base.baud", std::to_string(b) + ": 9600, 19200, 38400, 57600 or 115200");
    r.range("base.max_speed_m_s", c.base.max_speed_m_s, 0.05, 1.2);  // a walking pace; the Pioneer does 1.6
    r.range("base.max_turn_deg_s", c.base.max_turn_deg_s, 5.0, 180.0);
  }
  {
    const YAML::Node n = r.section(root, "gpio", "");
    r.only(n, "gpio", {"chip", "buttons", "outputs"});
    r.get(n, "chip", "gpio", c.gpio.chip);
    if (c.gpio.chip.empty()) r.fail("gpio.chip", "empty");
    const YAML::Node b = r.section(n, "buttons", "gpio");
    r.only(b, "gpio.buttons", {"go", "stop", "select"});
    c.gpio.buttons[static_cast<int>(Button::go)] = r.line(b, "go", "gpio.buttons");
    c.gpio.buttons[static_cast<int>(Button::stop)] = r.line(b, "stop", "gpio.buttons");
    c.gpio.buttons[static_cast<int>(Button::select)] = r.line(b, "select", "gpio.buttons");
    const YAML::Node o = r.section(n, "outputs", "gpio");
    r.only(o, "gpio.outputs", {"buzzer", "vibration"});
    c.gpio.outputs[static_cast<int>(Output::buzzer)] = r.line(o, "buzzer", "gpio.outputs");
    c.gpio.outputs[static_cast<int>(Output::vibration)] = r.line(o, "vibration", "gpio.outputs");
    // One line, one job: a button wired to the buzzer's pin would read its own pattern back.
    std::array<const GpioLine*, kButtonCount + kOutputCount> all{};
    for (int i = 0; i < kButtonCount; ++i) all[static_cast<std::size_t>(i)] = &c.gpio.buttons[static_cast<std::size_t>(i)];
    for (int i = 0; i < kOutputCount; ++i) all[static_cast<std::size_t>(kButtonCount + i)] = &c.gpio.outputs[static_cast<std::size_t>(i)];
    for (std::size_t i = 0; i < all.size(); ++i)
      for (std::size_t j = i + 1; j < all.size(); ++j) {
        const bool same = all[i]->offset >= 0 ? all[i]->offset == all[j]->offset : all[i]->name == all[j]->name;
        if (same) r.fail("gpio", "two lines share " + (all[i]->offset >= 0 ? "offset " + std::to_string(all[i]->offset) : "name " + all[i]->name));
      }
  }
  r.get(root, "state_dir", "", c.state_dir);
  if (c.state_dir.empty() || c.state_dir[0] != '/') r.fail("state_dir", "must be an absolute path");
  return c;
}

DeviceConfig load_device_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the device configuration");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_device_config(s.str(), path);
}

}  // namespace gd::hal
