#pragma once
// Helpers shared by the io sources; not part of the public surface.
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>

namespace deconflict::io::detail {

/// Every double of a summary or paper table is rounded to 6 decimals (micrometres, microseconds): far below what
/// any metric resolves, and it keeps the bytes independent of the last bits of round-off. Non-finite -> null.
inline nlohmann::ordered_json rounded(double x) {
  if (!std::isfinite(x)) return nullptr;
  const double r = std::round(x * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

/// Shortest round-trip text of a double, for messages.
inline std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// The dotted key path of `key` below `path` ("" is the top level).
inline std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

/// Writes a whole file; throws std::runtime_error naming it on failure.
void writeText(const std::filesystem::path& path, const std::string& text);

}  // namespace deconflict::io::detail
