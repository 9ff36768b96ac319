// State files edited under a checksum made right again (what a hand edit with a recomputed checksum,
// or another tool, writes): the loaders' checks behind the checksum, one value at a time.
#pragma once
#include <nlohmann/json.hpp>

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "vision/atomic_file.hpp"

namespace gd::test {

// `text` (a state file: its checksum over the sorted-key dump of the rest) with `edit` applied.
inline std::string resigned(const std::string& text, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(text);
  j.erase("checksum");
  edit(j);
  j["checksum"] = vision::fnv1a64_checksum(j.dump());
  return j.dump(2) + "\n";
}

// The JSON pointers of every number in j (where a value out of its type's range can hide).
inline void number_leaves(const nlohmann::json& j, const nlohmann::json::json_pointer& at, std::vector<nlohmann::json::json_pointer>& out) {
  if (j.is_number()) out.push_back(at);
  else if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) number_leaves(*it, at / it.key(), out);
  else if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) number_leaves(j[i], at / i, out);
}

// A hostile stand-in for a number: out of int's or float's range, fractional, negative, denormal, or
// not a number at all.
inline nlohmann::json hostile_value(std::mt19937& rng) {
  static const nlohmann::json kValues[] = {1e300, -1e300, 3.5e38, -3.5e38, 2147483648.0, -2147483649.0, 18446744073709551615ull,
                                           0.5, -0.0, 0, -1, 1e-320, "text", nullptr, nlohmann::json::array(), true};
  return kValues[std::uniform_int_distribution<std::size_t>(0, std::size(kValues) - 1)(rng)];
}

// Calls fn(at, value, text) for n files: `good` with one number after another (in turn, round the file)
// replaced by a hostile value under a good checksum. Returns how many numbers the file has.
template <class Fn>
std::size_t for_each_hostile_file(const std::string& good, int n, unsigned seed, Fn&& fn) {
  std::vector<nlohmann::json::json_pointer> leaves;
  number_leaves(nlohmann::json::parse(good), nlohmann::json::json_pointer(), leaves);
  if (leaves.empty()) return 0;
  std::mt19937 rng(seed);
  for (int i = 0; i < n; ++i) {
    const nlohmann::json::json_pointer& at = leaves[static_cast<std::size_t>(i) % leaves.size()];
    const nlohmann::json v = hostile_value(rng);
    fn(at, v, resigned(good, [&](nlohmann::json& j) { j[at] = v; }));
  }
  return leaves.size();
}

}  // namespace gd::test
