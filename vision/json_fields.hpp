// Typed reads of a JSON object's fields for the dog's state files (routes, calibration): each throws
// std::runtime_error naming the field, so that a loader refuses the file whole with that message.
//
// Why the range checks: a JSON number is a double up to 1.8e308, and a cast of a double outside the
// target's range (int, float) is undefined behaviour; a file whose checksum was recomputed over
// such a value (a hand edit, another tool) must be refused, not read as whatever the cast gives.
#pragma once
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace gd::vision::json_fields {

using nlohmann::json;

// j[key], which must exist and have `type` (number_float: any number; number_integer: any integer).
inline const json& field(const json& j, const char* key, json::value_t type) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(std::string("missing field '") + key + "'");
  const json& v = j.at(key);
  const bool ok = type == json::value_t::number_float     ? v.is_number()
                  : type == json::value_t::number_integer ? v.is_number_integer()
                                                          : v.type() == type;
  if (!ok) throw std::runtime_error(std::string("field '") + key + "' has the wrong type");
  return v;
}

inline double number(const json& j, const char* key) { return field(j, key, json::value_t::number_float).get<double>(); }

// A value stored as a float: a number within float's range (`what` names it in the message).
inline float to_float(const json& v, const char* what) {
  if (!v.is_number()) throw std::runtime_error(std::string("'") + what + "' is not a number");
  const double d = v.get<double>();
  if (!(std::abs(d) <= static_cast<double>(std::numeric_limits<float>::max())))
    throw std::runtime_error(std::string("'") + what + "' is out of range for a float");
  return static_cast<float>(d);
}
inline float number_f(const json& j, const char* key) { return to_float(field(j, key, json::value_t::number_float), key); }

// A value that is a whole number in [lo, hi] (written as 3 or 3.0).
inline int to_whole(const json& v, const char* what, int lo, int hi) {
  if (!v.is_number()) throw std::runtime_error(std::string("'") + what + "' is not a number");
  const double d = v.get<double>();
  if (!(d >= lo && d <= hi) || d != std::floor(d))
    throw std::runtime_error(std::string("'") + what + "' is not a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(d);
}
inline int whole(const json& j, const char* key, int lo, int hi) { return to_whole(field(j, key, json::value_t::number_float), key, lo, hi); }

// The file's "version" against the newest this firmware reads: "" or why the file is refused (`kind`
// names the file: "route", "calibration"). Compared as the double it is, named as the file writes it.
inline std::string version_problem(const json& j, int newest, const char* kind) {
  const double v = number(j, "version");
  if (v > newest) return std::string(kind) + " version " + j.at("version").dump() + " is newer than this firmware reads (" + std::to_string(newest) + ")";
  if (!(v >= 1) || v != std::floor(v)) return std::string("bad ") + kind + " version " + j.at("version").dump();
  return "";
}

// An array of whole numbers in [lo, hi].
inline std::vector<int> wholes(const json& j, const char* key, int lo, int hi) {
  const json& a = field(j, key, json::value_t::array);
  std::vector<int> out;
  out.reserve(a.size());
  for (const json& v : a) out.push_back(to_whole(v, key, lo, hi));
  return out;
}

}  // namespace gd::vision::json_fields
