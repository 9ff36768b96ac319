// Link-time board selection: this file makes the real guide dog (hal/linux) the board of the binary.
#include "hal/board.hpp"
#include "linux_board.hpp"

namespace gd::hal {

namespace {
std::string config_path(const BoardOptions& o) { return o.config_path.empty() ? kDefaultDeviceConfig : o.config_path; }
}  // namespace

std::unique_ptr<Board> Board::create(const BoardOptions& options) { return std::make_unique<LinuxBoard>(load_device_config(config_path(options))); }
std::string Board::default_state_dir(const BoardOptions& options) { return load_device_config(config_path(options)).state_dir; }

}  // namespace gd::hal
