#pragma once
// Helpers shared by the io sources; not part of the public surface.
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>

namespace deconflict::io::detail {

/// Shortest round-trip text of a double, for messages.
inline std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// The dotted key path of `key` below `path` ("" is the top level).
inline std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }


}  // namespace deconflict::io::detail
