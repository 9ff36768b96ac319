// Link-time board selection: this file makes the real guide dog (hal/linux) the board of the binary.
#include "hal/board.hpp"
#include "linux_board.hpp"

namespace gd::hal {

std::unique_ptr<Board> Board::create(const BoardOptions& options) {
  const std::string path = options.config_path.empty() ? kDefaultDeviceConfig : options.config_path;
  return std::make_unique<LinuxBoard>(load_device_config(path));
}

}  // namespace gd::hal
