// SIL: `guidedog eval mission` refuses a request whose variations leave 1..999 (--first, --runs) with a
// message, before it teaches anything (the full evaluation is too long for a test; the README's rows are
// its runs).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "../test_files.hpp"

namespace {

// Runs the command with standard error to a file; returns the exit status and that text.
int run(const std::string& args, std::string& err) {
  const std::string err_path = gd::test::temp_path("gd_sil_eval_mission.err").string();
  const std::string out_dir = gd::test::temp_path("gd_sil_eval_mission_out").string();
  std::filesystem::remove_all(out_dir);
  const std::string cmd = std::string(GUIDEDOG_BINARY_DIR) + "/firmware/guidedog eval mission " + args + " --out " + out_dir + " > /dev/null 2> " + err_path;
  const int rc = std::system(cmd.c_str());
  err = gd::test::slurp(err_path);
  // Refused before any work: no world folder was made.
  EXPECT_FALSE(std::filesystem::exists(out_dir)) << cmd;
  return rc;
}

TEST(EvalMissionArgs, VariationsOutsideTheirRangeAreRefusedWithAMessage) {
  std::string err;
  EXPECT_NE(run("--first 0 --runs 2", err), 0);
  EXPECT_NE(err.find("--first"), std::string::npos) << err;
  EXPECT_NE(run("--first 995 --runs 10", err), 0);
  EXPECT_NE(err.find("1..999"), std::string::npos) << err;
  EXPECT_NE(run("--runs 0", err), 0);
  EXPECT_NE(err.find("--runs"), std::string::npos) << err;
}

}  // namespace
