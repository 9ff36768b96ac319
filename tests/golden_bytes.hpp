// Golden byte sequences transcribed from ../shared/docs/pioneer-arcos-protocol.md section 6 (real ARIA encoder,
// real AMRISim captures). Tests compare the project's encoder and robot simulator against them.
#pragma once
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace gd::test {

inline std::vector<std::uint8_t> hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) out.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
  return out;
}

struct GoldenCommand {
  const char* what;
  int cmd;
  enum Kind { none, integer, two_bytes, string } kind;
  int a, b;
  const char* bytes;
};

inline const std::vector<GoldenCommand>& golden_commands() {
  static const std::vector<GoldenCommand> g = {
      {"SYNC0/PULSE", 0, GoldenCommand::none, 0, 0, "FA FB 03 00 00 00"},
      {"SYNC1/OPEN", 1, GoldenCommand::none, 0, 0, "FA FB 03 01 00 01"},
      {"SYNC2/CLOSE", 2, GoldenCommand::none, 0, 0, "FA FB 03 02 00 02"},
      {"OPEN 1", 1, GoldenCommand::integer, 1, 0, "FA FB 06 01 3B 01 00 02 3B"},
      {"ENABLE 1", 4, GoldenCommand::integer, 1, 0, "FA FB 06 04 3B 01 00 05 3B"},
      {"ENABLE 0", 4, GoldenCommand::integer, 0, 0, "FA FB 06 04 3B 00 00 04 3B"},
      {"VEL 200", 11, GoldenCommand::integer, 200, 0, "FA FB 06 0B 3B C8 00 D3 3B"},
      {"VEL -200", 11, GoldenCommand::integer, -200, 0, "FA FB 06 0B 1B C8 00 D3 1B"},
      {"VEL 0", 11, GoldenCommand::integer, 0, 0, "FA FB 06 0B 3B 00 00 0B 3B"},
      {"RVEL 30", 21, GoldenCommand::integer, 30, 0, "FA FB 06 15 3B 1E 00 33 3B"},
      {"RVEL -30", 21, GoldenCommand::integer, -30, 0, "FA FB 06 15 1B 1E 00 33 1B"},
      {"HEAD 90", 12, GoldenCommand::integer, 90, 0, "FA FB 06 0C 3B 5A 00 66 3B"},
      {"DHEAD -45", 13, GoldenCommand::integer, -45, 0, "FA FB 06 0D 1B 2D 00 3A 1B"},
      {"MOVE 1000", 8, GoldenCommand::integer, 1000, 0, "FA FB 06 08 3B E8 03 F0 3E"},
      {"VEL2 10,10", 32, GoldenCommand::two_bytes, 10, 10, "FA FB 06 20 3B 0A 0A 2A 45"},
      {"VEL2 -5,5", 32, GoldenCommand::two_bytes, -5, 5, "FA FB 06 20 1B FB 04 1B 1F"},
      {"SETV 500", 6, GoldenCommand::integer, 500, 0, "FA FB 06 06 3B F4 01 FA 3C"},
      {"SETRV 100", 10, GoldenCommand::integer, 100, 0, "FA FB 06 0A 3B 64 00 6E 3B"},
      {"SETA 300", 5, GoldenCommand::integer, 300, 0, "FA FB 06 05 3B 2C 01 31 3C"},
      {"SETA -300", 5, GoldenCommand::integer, -300, 0, "FA FB 06 05 1B 2C 01 31 1C"},
      {"SETO", 7, GoldenCommand::none, 0, 0, "FA FB 03 07 00 07"},
      {"STOP", 29, GoldenCommand::none, 0, 0, "FA FB 03 1D 00 1D"},
      {"ESTOP", 55, GoldenCommand::none, 0, 0, "FA FB 03 37 00 37"},
      {"SONAR 0", 28, GoldenCommand::integer, 0, 0, "FA FB 06 1C 3B 00 00 1C 3B"},
      {"SONAR 1", 28, GoldenCommand::integer, 1, 0, "FA FB 06 1C 3B 01 00 1D 3B"},
      {"CONFIG", 18, GoldenCommand::none, 0, 0, "FA FB 03 12 00 12"},
      {"ENCODER 2", 19, GoldenCommand::integer, 2, 0, "FA FB 06 13 3B 02 00 15 3B"},
      {"ENCODER 0", 19, GoldenCommand::integer, 0, 0, "FA FB 06 13 3B 00 00 13 3B"},
      {"SAY 05 40", 15, GoldenCommand::string, 0x05, 0x40, "FA FB 07 0F 2B 02 05 40 11 70"},
      {"CONFIG 1", 18, GoldenCommand::integer, 1, 0, "FA FB 06 12 3B 01 00 13 3B"},
      {"HOSTBAUD 2", 50, GoldenCommand::integer, 2, 0, "FA FB 06 32 3B 02 00 34 3B"},
      {"BATTERYINFO 1", 62, GoldenCommand::integer, 1, 0, "FA FB 06 3E 3B 01 00 3F 3B"},
      {"SETV 3000", 6, GoldenCommand::integer, 3000, 0, "FA FB 06 06 3B B8 0B BE 46"},
      {"SETRV 150", 10, GoldenCommand::integer, 150, 0, "FA FB 06 0A 3B 96 00 A0 3B"},
      {"SETRA 100", 23, GoldenCommand::integer, 100, 0, "FA FB 06 17 3B 64 00 7B 3B"},
      {"SETRA -100", 23, GoldenCommand::integer, -100, 0, "FA FB 06 17 1B 64 00 7B 1B"},
      {"CLOSE 1", 2, GoldenCommand::integer, 1, 0, "FA FB 06 02 3B 01 00 03 3B"},
  };
  return g;
}

// Robot-side captures from AMRISim (p3dx-sh).
inline const char* kSync2ReplyAmrisim =
    "FA FB 1B 02 41 4D 52 49 53 69 6D 00 50 69 6F 6E 65 65 72 00 70 33 64 78 2D 73 68 00 5F 52";
inline const char* kSipAtRest =
    "FA FB 56 32 00 00 00 00 00 00 00 00 00 00 82 00 00 00 00 1E 00 00 10 00 88 13 01 88 13 02 88 13 03 88 13 "
    "04 88 13 05 88 13 06 88 13 07 88 13 08 88 13 09 88 13 0A 88 13 0B 88 13 0C 88 13 0D 88 13 0E 88 13 0F 88 "
    "13 00 00 00 FF FF 82 00 00 00 00 00 00 00 00 81 00 E7 2B";
inline const char* kSipMoving =
    "FA FB 56 32 F4 01 89 00 49 01 A8 00 E7 00 82 00 00 00 00 1F 00 00 10 00 88 13 01 88 13 02 88 13 03 88 13 "
    "04 88 13 05 88 13 06 88 13 07 88 13 08 88 13 09 88 13 0A 88 13 0B 88 13 0C 88 13 0D 88 13 0E 88 13 0F 88 "
    "13 00 00 00 FF FF 82 00 00 64 00 00 00 00 00 81 00 51 80";

}  // namespace gd::test
