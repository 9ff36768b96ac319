// Link-time board selection: this file makes the real guide dog (hal/linux) the board of the binary.
#include <stdexcept>

#include "hal/board.hpp"
#include "linux_board.hpp"

namespace gd::hal {

namespace {
std::string config_path(const BoardOptions& o) { return o.config_path.empty() ? kDefaultDeviceConfig : o.config_path; }
}  // namespace

std::unique_ptr<Board> Board::create(const BoardOptions& options) {
  // The simulated user's presses and pulls have no meaning on the real dog: refuse them rather than ignore.
  if (!options.presses.empty() || !options.unplug.empty())
    throw std::runtime_error("--press and --unplug act on the simulated dog only; on this board press the buttons and pull the cables");
  return std::make_unique<LinuxBoard>(load_device_config(config_path(options)));
}
std::string Board::default_state_dir(const BoardOptions& options) { return load_device_config(config_path(options)).state_dir; }

}  // namespace gd::hal
