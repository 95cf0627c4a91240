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

/// kTurnRateBound in the unit of the files' `_deg_s` keys.
inline constexpr Bound kTurnRateDegBound{radToDeg(kTurnRateBound.max), kTurnRateBound.quantity, "deg/s"};


}  // namespace deconflict::io::detail
