// Link-time board selection: this file makes the simulated guide dog the board of the binary.
#include "hal/board.hpp"
#include "sim_dog.hpp"

namespace gd::hal {

std::unique_ptr<Board> Board::create(const BoardOptions& options) { return std::make_unique<sim::SimDog>(options); }
std::string Board::default_state_dir(const BoardOptions&) { return "state"; }

}  // namespace gd::hal
