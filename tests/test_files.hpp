// Small file helpers shared by the tests.
#pragma once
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

}  // namespace gd::test
