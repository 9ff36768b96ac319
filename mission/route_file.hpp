// Route files in the dog's state directory: one human-readable, versioned JSON file per route, written
// atomically (temporary file, fsync, rename; the previous version kept as FILE.prev) with a checksum. A
// corrupt, truncated, foreign or newer file is refused whole with a clear message.
#pragma once
#include <string>
#include <vector>

#include "path_map.hpp"

namespace gd::mission {

constexpr int kRouteFileVersion = 1;
constexpr const char* kRouteFormat = "guidedog_route";

struct RouteStatus {
  bool ok = false;
  std::string reason;  // "<path>: <what is wrong>"
};

std::string route_path(const std::string& state_dir, const std::string& name);  // state_dir/routes/NAME.route.json
// Validates, then writes. On failure the saved file is as it was.
RouteStatus save_route(const std::string& path, const Route& r);
// All or nothing: `out` is only assigned a complete, validated route.
RouteStatus load_route(const std::string& path, Route& out);
// Falls back to FILE.prev (the version before the last save) when FILE is refused.
RouteStatus load_route_or_previous(const std::string& path, Route& out);
// Names of the routes in state_dir/routes, sorted (the blind user selects by number in this order).
std::vector<std::string> list_routes(const std::string& state_dir);

}  // namespace gd::mission
