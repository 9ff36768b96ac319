// Small file helpers shared by the tests.
#pragma once
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace gd::test {

// The whole file as a string ("" if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The temporary paths this test program handed out. They are removed when every test of the program
// passed and kept (and named) when one failed, for the engineer to read; without this each full run
// left about 0.5 GB in /tmp (the flash tests' stand-in dogs), on a CI machine whose disk has run short.
class TempPaths : public ::testing::EmptyTestEventListener {
 public:
  static TempPaths& instance() {
    static TempPaths* const self = [] {
      auto* t = new TempPaths;  // owned by gtest's listener list from here on
      ::testing::UnitTest::GetInstance()->listeners().Append(t);
      return t;
    }();
    return *self;
  }
  void add(const std::filesystem::path& p) {
    const std::lock_guard<std::mutex> lock(mu_);
    for (const auto& q : paths_)
      if (q == p) return;
    paths_.push_back(p);
  }
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    const std::lock_guard<std::mutex> lock(mu_);
    for (const auto& p : paths_) {
      std::error_code ec;
      if (!std::filesystem::exists(p, ec)) continue;
      if (unit.Passed()) std::filesystem::remove_all(p, ec);
      else std::fprintf(stderr, "test output kept: %s\n", p.c_str());
    }
  }

 private:
  TempPaths() = default;
  std::mutex mu_;
  std::vector<std::filesystem::path> paths_;
};

// A path in the temporary folder that is this process's own: two test runs on one machine (two build
// trees, or a developer's run beside CI) must not share a folder. Removed at the end of a passing run.
inline std::filesystem::path temp_path(const std::string& name) {
  std::string n = name;
  n += '_';
  n += std::to_string(static_cast<long>(::getpid()));
  const std::filesystem::path p = std::filesystem::temp_directory_path() / n;
  TempPaths::instance().add(p);
  return p;
}

}  // namespace gd::test
