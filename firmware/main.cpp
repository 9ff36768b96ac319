// guidedog: the machine guide dog's firmware. One binary; its tools are subcommands.
#include <cstdio>
#include <exception>
#include <vector>

#include "commands.hpp"
#include "hal/linux/journal_stream.hpp"

int main(int argc, char** argv) {
  (void)gd::hal::journal_priorities_for_stderr();  // under systemd: stderr lines at error priority
  // Progress lines reach the journal (or a log being followed) as they happen, not at exit: stdout into a
  // pipe or a file is otherwise fully buffered.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  CLI::App app{"guidedog: firmware of the machine guide dog (Pioneer 3 base, two-mirror omni-camera).\n"
               "The board (simulated dog or real hardware) is chosen when the binary is linked."};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, gd::firmware::CommandFn>> commands;
  gd::firmware::CommandFn run_fn = gd::firmware::add_run_command(app);
  gd::firmware::CommandFn teach_fn = gd::firmware::add_teach_command(app);
  CLI::App* pano = nullptr;
  gd::firmware::CommandFn pano_fn = gd::firmware::add_pano_calibrate_command(app);
  pano = app.get_subcommand("pano-calibrate");
  gd::firmware::CommandFn calibrate_fn = gd::firmware::add_calibrate_command(app);
  CLI::App* calibrate = app.get_subcommand("calibrate");
  gd::firmware::add_console_command(app, commands);
  gd::firmware::add_device_commands(app, commands);
  gd::firmware::add_board_tools(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.got_subcommand("run")) return run_fn();
    if (app.got_subcommand("teach")) return teach_fn();
    if (pano->parsed()) return pano_fn();
    if (calibrate->parsed()) return calibrate_fn();
    for (auto& [sub, fn] : commands)
      if (sub->parsed()) return fn();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "guidedog: %s\n", e.what());
    return 2;
  }
  return 1;
}
