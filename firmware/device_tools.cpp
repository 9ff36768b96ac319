// Board tools of the linux board: none beyond the commissioning tools every build has (cmd_device.cpp);
// the simulator's tools (render, eval, report) exist only with the sim board.
#include "commands.hpp"

namespace gd::firmware {

void add_board_tools(CLI::App&, std::vector<std::pair<CLI::App*, CommandFn>>&) {}

}  // namespace gd::firmware
