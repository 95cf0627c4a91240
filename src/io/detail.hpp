#pragma once
// Helpers shared by the io sources; not part of the public surface.
#include <nlohmann/json.hpp>

#include <deconflict/bounds.hpp>
#include <deconflict/types.hpp>

#include <cmath>
#include <filesystem>
#include <string>

namespace deconflict::io::detail {

/// Shortest round-trip text of a double, for messages.
inline std::string num(double x) { return deconflict::detail::shortest(x); }

/// The dotted key path of `key` below `path` ("" is the top level).
inline std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

/// True when `s` is well-formed UTF-8 (what a JSON output may hold): no stray continuation byte, no truncated or
/// overlong sequence, no surrogate, nothing past U+10FFFF.
inline bool validUtf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    unsigned long cp = n == 1 ? c : n == 2 ? (c & 0x1Fu) : n == 3 ? (c & 0x0Fu) : (c & 0x07u);
    for (std::size_t k = 1; k < n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) return false;
      cp = cp << 6 | (d & 0x3Fu);
    }
    constexpr unsigned long kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n;
  }
  return true;
}

/// kTurnRateBound in the unit of the files' `_deg_s` keys.
inline constexpr Bound kTurnRateDegBound{radToDeg(kTurnRateBound.max), kTurnRateBound.quantity, "deg/s"};


}  // namespace deconflict::io::detail
