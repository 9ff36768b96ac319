// The real board's devices, created once from the configuration.
#include "linux_board.hpp"

namespace gd::hal {

LinuxBoard::LinuxBoard(const DeviceConfig& cfg)
    : cfg_(cfg), camera_(cfg.camera), serial_(cfg.base.port, cfg.base.baud), handle_(cfg.gpio) {}

}  // namespace gd::hal
