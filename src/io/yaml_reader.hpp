#pragma once
// The checked YAML reading shared by the scenario and encounter-model loaders: every value is checked as it is
// read, so an error names the file, the line and the key path (ScenarioError). Internal to src/io.
#include <deconflict/io/scenario.hpp>

#include <deconflict/bounds.hpp>

#include "detail.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace deconflict::io::yaml {

using detail::join;
using detail::num;

/// A value in the file: its node, its key path and the line it is reported at.
struct Value {
  YAML::Node node;
  std::string path;
  int line = 0;
};

inline std::string kindOf(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return n.Tag() == "!" ? "the string \"" + n.Scalar() + "\"" : "\"" + n.Scalar() + "\"";
    default: return "nothing";
  }
}

inline int lineOf(const YAML::Node& n, int fallback) {
  const int line = n.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

/// A UAV id or scenario name: non-empty, not "." or "..", only letters, digits, '_', '-' and '.', so that it is
/// safe in CSV fields and as a directory name.
inline bool isIdentifier(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  });
}
inline constexpr const char* kIdentifierRule = "must be non-empty and use only letters, digits, '_', '-' and '.'";

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const Value& v, const std::string& what) const { throw ScenarioError(file_, v.line, v.path, what); }
  void check(bool ok, const Value& v, const std::string& what) const {
    if (!ok) fail(v, what);
  }

  double number(const Value& v) const {
    const YAML::Node& n = v.node;
    if (!n.IsScalar() || n.Tag() == "!") fail(v, "expected a number, got " + kindOf(n));
    std::string s = n.Scalar();
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == ".nan")
      fail(v, "must be finite, got " + s);
    const char* begin = s.c_str();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(begin, &end);
    const bool all_used = end != begin && *end == '\0';
    const bool plain = s.find_first_of("xXnN") == std::string::npos;  // no hex, inf or nan spellings
    if (!all_used || !plain) {
      if (!plain && all_used && !std::isfinite(x)) fail(v, "must be finite, got " + s);
      fail(v, "expected a number, got " + kindOf(n));
    }
    if (!std::isfinite(x)) fail(v, "must be finite, got " + s);
    return x;
  }

  double positive(const Value& v) const {
    const double x = number(v);
    check(x > 0.0, v, "must be > 0, got " + num(x));
    return x;
  }
  double nonNegative(const Value& v) const {
    const double x = number(v);
    check(x >= 0.0, v, "must be >= 0, got " + num(x));
    return x;
  }
  /// lo < x <= hi.
  double inRange(const Value& v, double lo, double hi) const {
    const double x = number(v);
    check(x > lo && x <= hi, v, "must be in (" + num(lo) + ", " + num(hi) + "], got " + num(x));
    return x;
  }

  /// The readings above with the magnitude within a bound of bounds.hpp, reported at `v` with the bound.
  double number(const Value& v, const Bound& b) const { return bounded(v, number(v), b); }
  double positive(const Value& v, const Bound& b) const { return bounded(v, positive(v), b); }
  double nonNegative(const Value& v, const Bound& b) const { return bounded(v, nonNegative(v), b); }
  Vec3 vec3(const Value& v, const Bound& b) const {
    const Vec3 x = vec3(v);
    check(within(b, x), v, beyond(b, magnitude(x)));
    return x;
  }

  Vec3 vec3(const Value& v) const {
    const YAML::Node& n = v.node;
    if (!n.IsSequence()) fail(v, "expected a list of 3 numbers, got " + kindOf(n));
    if (n.size() != 3) fail(v, "expected a list of 3 numbers, got " + std::to_string(n.size()) + " elements");
    Vec3 out;
    for (std::size_t i = 0; i < 3; ++i) {
      const Value e{n[i], v.path + "[" + std::to_string(i) + "]", lineOf(n[i], v.line)};
      out[static_cast<Eigen::Index>(i)] = number(e);
    }
    return out;
  }

  std::string string(const Value& v) const {
    if (!v.node.IsScalar()) fail(v, "expected a string, got " + kindOf(v.node));
    // Strings reach summary.json and the other JSON outputs, which hold UTF-8 only (found by fuzz target
    // scenario_yaml: a description with a stray byte made summary.json's writer throw).
    check(detail::validUtf8(v.node.Scalar()), v, "expected UTF-8 text, got bytes that are not");
    return v.node.Scalar();
  }

  /// Letters, digits, '_', '-', '.': safe in CSV fields and as a directory name (isIdentifier).
  std::string identifier(const Value& v) const {
    const std::string s = string(v);
    check(isIdentifier(s), v, "\"" + s + "\" " + kIdentifierRule);
    return s;
  }

  /// True when `v` is the word true or false (any case, unquoted).
  bool isBoolean(const Value& v) const {
    if (!v.node.IsScalar() || v.node.Tag() == "!") return false;
    std::string s = v.node.Scalar();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s == "true" || s == "false";
  }

  bool boolean(const Value& v) const {
    if (!isBoolean(v)) fail(v, "expected true or false, got " + kindOf(v.node));
    return std::tolower(static_cast<unsigned char>(v.node.Scalar().front())) == 't';
  }

  std::uint64_t unsignedInteger(const Value& v) const {
    if (v.node.IsScalar() && v.node.Tag() != "!") {
      const std::string& s = v.node.Scalar();
      std::uint64_t x = 0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
      if (r.ec == std::errc() && r.ptr == s.data() + s.size()) return x;
    }
    fail(v, "expected a whole number >= 0, got " + kindOf(v.node));
  }

  /// One of `names`; returns its index.
  std::size_t choice(const Value& v, std::initializer_list<const char*> names) const {
    const std::string s = string(v);
    std::size_t i = 0;
    std::string list;
    for (const char* name : names) {
      if (s == name) return i;
      list += (i++ ? " | " : "") + std::string(name);
    }
    fail(v, "\"" + s + "\" is not one of " + list);
  }

 private:
  double bounded(const Value& v, double x, const Bound& b) const {
    check(within(b, x), v, beyond(b, std::abs(x)));
    return x;
  }
  std::string file_;
};


/// A mapping whose keys are all known. Missing keys are reported at the line of the mapping's own key.
class Map {
 public:
  Map(const Reader& r, const Value& self, std::initializer_list<const char*> known)
      : Map(r, self, std::span<const char* const>(known.begin(), known.size())) {}
  /// The same with the known keys in a list built elsewhere (a table of fields).
  Map(const Reader& r, const Value& self, std::span<const char* const> known) : r_(r), self_(self) {
    if (!self.node.IsMap()) r.fail(self, "expected a mapping, got " + kindOf(self.node));
    std::set<std::string> seen;
    for (auto it = self.node.begin(); it != self.node.end(); ++it) {
      const YAML::Node key_node = it->first;
      const int line = lineOf(key_node, self.line);
      const std::string key = key_node.IsScalar() ? key_node.Scalar() : std::string("?");
      const Value key_value{key_node, join(self.path, key), line};
      if (!key_node.IsScalar()) r.fail(key_value, "a key must be a plain name");
      if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) == known.end()) {
        std::string list;
        for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
        r.fail(key_value, "unknown key (known here: " + list + ")");
      }
      if (!seen.insert(key).second) r.fail(key_value, "duplicate key");
      entries_.push_back({it->second, key_value.path, line});
      keys_.push_back(key);
    }
  }

  const Value* find(const std::string& key) const {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (keys_[i] == key) return &entries_[i];
    return nullptr;
  }
  const Value& require(const std::string& key) const {
    if (const Value* v = find(key)) return *v;
    r_.fail(self_, "missing required key '" + key + "'");
  }
  const Value& self() const { return self_; }

  double number(const std::string& key, double fallback) const { return find(key) ? r_.number(*find(key)) : fallback; }

 private:
  const Reader& r_;
  Value self_;
  std::vector<Value> entries_;
  std::vector<std::string> keys_;
};


// The run settings a scenario file shares with a .daa settings file (defined in scenario.cpp).

/// `limits:` into `lim`, each key checked as read, then FixedWingLimits::validate (reported at `v`).
void readLimits(const Reader& r, const Value& v, model::FixedWingLimits& lim);
/// `sensing:` into `out`: an optional `preset` (sim::sensingPreset names), then any of Sensing's keys overriding it,
/// each checked as read, then Sensing::validate at `t_sam_s` (reported at `v`). An unknown preset names the known.
void readSensing(const Reader& r, const Value& v, double t_sam_s, sim::Sensing& out);
/// `wind:` into `out` (velocity_mps, gust_sigma_h_mps, gust_sigma_v_mps, gust_correlation_s, gust_step_s), then
/// Wind::validate (reported at `v`).
void readWind(const Reader& r, const Value& v, sim::Wind& out);
/// The volume keys of `m` (`volume:` sphere | cylinder | do365 and its kind's thresholds; a key of another kind is
/// refused by name): do365's unset keys are DO-365's (or, with `noncooperative: true`, the non-cooperative
/// variant's); the sphere takes `radius_m` when `radius_given` (an alert level), else it is r_safe's.
core::WellClearVolume readVolume(const Reader& r, const Map& m, bool radius_given);
/// `well_clear:` (a volume, and `nmac: {dthr_m, zthr_m}`) into `volume` and `nmac`.
void readWellClear(const Reader& r, const Value& v, core::WellClearVolume& volume, core::WellClearVolume& nmac);
/// `alerting:` (lookahead_s (0: unlimited), hysteresis_s, persistence_s, m, n, levels: a list of 1..3 volumes with
/// alerting_time_s and early_alerting_time_s) over `out`, then AlertingParams::validate (reported at `v`).
void readAlerting(const Reader& r, const Value& v, core::AlertingParams& out);
/// `avoidance:` into `g`; r_safe_m and c_r are required when `radius_required` (a scenario), optional otherwise.
void readAvoidance(const Reader& r, const Value& v, core::GuidanceParams& g, bool radius_required);
/// A strategy parameter's value as a file or a command line gives it: true / false a flag, a word that is not a
/// number (a letter first) a choice, anything else a number (Reader::number's rules).
sim::ParameterValue parameterValue(const Reader& r, const Value& v);
/// `strategy_params:`, strategy name to parameter name to a value (parameterValue).
void readStrategyParams(const Reader& r, const Value& v, sim::StrategyParams& out);
/// Checks a `strategy_params:` block read by readStrategyParams, key by key at each key's line (the strategy
/// built for `probe` with the key over probe's strategy_params: strategyParamProblem), then every strategy with
/// the whole block; fails "FILE:LINE: strategy_params.NAME.KEY: what" (an unknown strategy at its name's line).
void checkStrategyParams(const Reader& r, const Value& v, const sim::StrategyParams& params, const sim::Scenario& probe);
/// The ownship keys of `m` (id, position_m, velocity_mps, heading_rate_rad_s) into `own`, the speed, elevation and
/// heading rate checked against `lim` (named "limits" when `limits_value`, else "the default limits").
void readOwnshipFields(const Reader& r, const Map& m, const model::FixedWingLimits& lim, const Value* limits_value,
                       sim::OwnshipSpec& own);
/// An intruder's keys of `m` (id, position_m, velocity_mps, heading_rate_rad_s, acceleration_mps2,
/// acceleration_period_s, acceleration_knots_mps2, acceleration_knot_interval_s), its motion validated.
sim::IntruderSpec readIntruderFields(const Reader& r, const Map& m);
/// The `aircraft:` list (aircraft_yaml.cpp) into s.aircraft, s.ownship (its first equipped aircraft) and s.intruders
/// (its scripted ones); s.limits, s.t_sam_s and s.guidance must be read already.
void readAircraftList(const Reader& r, const Value& v, const Value* limits_value, sim::Scenario& s);
/// Each aircraft's `strategy` is a known name (reported at its line), and every equipped aircraft's strategy can be
/// built (strategies::makeStrategies; clairvoyant refuses several equipped aircraft), reported at `v`.
void checkAircraftStrategies(const Reader& r, const Value& v, const sim::Scenario& s,
                             const std::string& default_strategy);
/// The `traffic:` block (conflict_range_m, max_neighbours) into `out`.
void readTrafficSettings(const Reader& r, const Value& v, sim::TrafficSettings& out);
/// dt_s must divide t_sam_s into a whole number of steps; reported at m's dt_s, else its t_sam_s, else m itself.
void checkTimeSteps(const Reader& r, const Map& m, double dt_s, double t_sam_s);
/// Sets the guidance limits that follow the model's (ES climb / dive, recovery turn rate) and t_sam.
void deriveGuidance(const model::FixedWingLimits& lim, double t_sam_s, core::GuidanceParams& g);
/// deriveGuidance, then GuidanceParams::validate, reported at `where`.
void completeGuidance(const Reader& r, const Value& where, const model::FixedWingLimits& lim, double t_sam_s,
                      core::GuidanceParams& g);

/// Parses a whole YAML file; a missing file or a syntax error is a ScenarioError naming the file (and line).
inline YAML::Node loadFile(const std::string& file) {
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(file, 0, "", "cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "syntax", e.msg);
  }
}

/// YAML text that did not come from a file (the Python bindings' dicts); `source` stands for the file in errors.
inline YAML::Node loadText(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "syntax", e.msg);
  }
}

}  // namespace deconflict::io::yaml
