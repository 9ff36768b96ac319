// The guidedog subcommands: each registers itself on the CLI and runs from main().
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace gd::firmware {

using CommandFn = std::function<int()>;

// Each returns the function that runs the subcommand once CLI11 has parsed its options.
CommandFn add_run_command(CLI::App& app);
CommandFn add_teach_command(CLI::App& app);
CommandFn add_pano_calibrate_command(CLI::App& app);
CommandFn add_calibrate_command(CLI::App& app);
// `guidedog console`: the trainer's end of the trainer mode's console socket.
void add_console_command(CLI::App& app, std::vector<std::pair<CLI::App*, CommandFn>>& out);
// Commissioning tools for the real devices (every build): base-check, camera-check, buttons-check, check-config.
void add_device_commands(CLI::App& app, std::vector<std::pair<CLI::App*, CommandFn>>& out);
// Tools that only the linked board provides (sim: render, check-scene).
void add_board_tools(CLI::App& app, std::vector<std::pair<CLI::App*, CommandFn>>& out);

}  // namespace gd::firmware
