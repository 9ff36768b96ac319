// Small file helpers shared by the tests.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace gd::test {

// The whole file as a string ("" if it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A path in the temporary folder that is this process's own: two test runs on one machine (two build
// trees, or a developer's run beside CI) must not share a folder.
inline std::filesystem::path temp_path(const std::string& name) {
  std::string n = name;
  n += '_';
  n += std::to_string(static_cast<long>(::getpid()));
  return std::filesystem::temp_directory_path() / n;
}

}  // namespace gd::test
