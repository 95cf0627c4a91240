#pragma once
// The JSON-lines services' line reading: typed field access whose errors name the field (private to io).
#include <deconflict/bounds.hpp>
#include <deconflict/core/alerting.hpp>
#include <deconflict/core/avoidance.hpp>
#include <deconflict/types.hpp>

#include <nlohmann/json.hpp>

#include "detail.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

namespace deconflict::io::line {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

/// A bad field of the current line.
struct LineError {
  std::string field;
  std::string what;
};

inline std::string typeOf(const json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

inline void checkKeys(const json& object, const std::string& path, std::initializer_list<const char*> known) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (std::find_if(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }) == known.end()) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw LineError{detail::join(path, it.key()), "unknown field (known: " + list + ")"};
    }
  }
}

inline const json& object(const json& parent, const std::string& path, const char* key) {
  const std::string field = detail::join(path, key);
  if (!parent.contains(key)) throw LineError{field, "missing"};
  const json& j = parent.at(key);
  if (!j.is_object()) throw LineError{field, "expected an object, got " + typeOf(j)};
  return j;
}

inline double number(const json& j, const std::string& field) {
  // nlohmann keeps an out-of-range literal such as 1e999 as infinity; JSON has no NaN.
  if (!j.is_number()) throw LineError{field, "expected a number, got " + typeOf(j)};
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw LineError{field, "must be finite, got " + detail::num(x)};
  return x;
}

inline Vec3 vec3(const json& parent, const std::string& path, const char* key) {
  const std::string field = detail::join(path, key);
  if (!parent.contains(key)) throw LineError{field, "missing"};
  const json& j = parent.at(key);
  if (!j.is_array()) throw LineError{field, "expected an array of 3 numbers, got " + typeOf(j)};
  if (j.size() != 3) throw LineError{field, "expected an array of 3 numbers, got " + std::to_string(j.size()) + " elements"};
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) v[static_cast<Eigen::Index>(i)] = number(j[i], field + "[" + std::to_string(i) + "]");
  return v;
}

/// number() within a bound of bounds.hpp: the error names the field and the bound.
inline double number(const json& j, const std::string& field, const Bound& b) {
  const double x = number(j, field);
  if (!within(b, x)) throw LineError{field, beyond(b, std::abs(x))};
  return x;
}

/// vec3() with its magnitude within a bound of bounds.hpp.
inline Vec3 vec3(const json& parent, const std::string& path, const char* key, const Bound& b) {
  const Vec3 v = vec3(parent, path, key);
  if (!within(b, v)) throw LineError{detail::join(path, key), beyond(b, magnitude(v))};
  return v;
}

inline ojson vecJson(const Vec3& v) { return ojson::array({v.x(), v.y(), v.z()}); }

inline std::string errorLine(int line_number, const std::string& field, const std::string& what) {
  ojson e;
  e["error"] = "line " + std::to_string(line_number) + ": " + field + ": " + what;
  // The message may quote the line's bytes (a parse error's "last read", an unknown key), which need not be UTF-8:
  // written with U+FFFD in their place, not thrown as nlohmann's type_error 316 (found by fuzz target decide_line).
  return e.dump(-1, ' ', false, ojson::error_handler_t::replace);
}

/// nlohmann's messages start with "[json.exception.parse_error.101] "; the tag says nothing to a user.
inline std::string withoutTag(const std::string& what) {
  const auto close = what.find("] ");
  return what.rfind("[json.exception", 0) == 0 && close != std::string::npos ? what.substr(close + 2) : what;
}

/// The field being read when a SAX pass stopped, as the errors name fields ("intruders[0].position_m[1]"): to name
/// the number of a line that nlohmann refuses to parse (a literal beyond a double's range, out_of_range 406).
class FieldAtError : public nlohmann::json_sax<json> {
 public:
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.array) {
        p.append(1, '[').append(std::to_string(f.count)).append(1, ']');
      } else {
        if (!p.empty()) p.append(1, '.');
        p.append(f.key);
      }
    }
    return p.empty() ? "json" : p;
  }
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return push(false); }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return pop(); }
  bool start_array(std::size_t) override { return push(true); }
  bool end_array() override { return pop(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Frame {
    bool array = false;
    std::size_t count = 0;  // an array's elements read so far: the index of the one being read
    std::string key;        // an object's key being read
  };
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
    return true;
  }
  bool push(bool array) {
    frames_.push_back({.array = array, .count = 0, .key = {}});
    return true;
  }
  bool pop() {
    frames_.pop_back();
    return value();
  }
  std::vector<Frame> frames_;
};

/// Parses a line into an object. A blank line is an error like any other bad line: every line gets one answer, so
/// that answers line up with requests.
inline json parseObject(const std::string& text) {
  if (std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); }))
    throw LineError{"json", "blank line, expected an object (every line is answered)"};
  json input;
  try {
    input = json::parse(text);
  } catch (const json::parse_error& e) {
    throw LineError{"json", "not valid JSON: " + withoutTag(e.what())};
  } catch (const json::out_of_range& e) {
    // A number literal beyond a double's range (1e400): named by its field, as a value past a bound is.
    FieldAtError at;
    json::sax_parse(text, &at);
    const std::string what = withoutTag(e.what());  // "number overflow parsing '1e400'"
    const auto open = what.find('\''), close = what.rfind('\'');
    const std::string literal = open < close && close != std::string::npos ? what.substr(open + 1, close - open - 1) : what;
    throw LineError{at.path(), "must be finite, got " + literal + " (beyond the range of a double)"};
  }
  if (!input.is_object()) throw LineError{"json", "expected an object, got " + typeOf(input)};
  return input;
}

/// The ownship object: position and velocity (nonzero), and what else `extra` names (read by the caller).
struct OwnshipLine {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
};
inline OwnshipLine ownship(const json& input, std::initializer_list<const char*> known) {
  const json& own_j = object(input, "", "ownship");
  checkKeys(own_j, "ownship", known);
  OwnshipLine own;
  own.position_m = vec3(own_j, "ownship", "position_m", kPositionBound);
  own.velocity_mps = vec3(own_j, "ownship", "velocity_mps", kSpeedBound);
  if (!(own.velocity_mps.norm() > 0.0)) throw LineError{"ownship.velocity_mps", "speed must be > 0, got 0"};
  return own;
}

/// The intruders array: each with a string id, a position and a velocity.
struct IntruderLine {
  std::string id;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
};
inline std::vector<IntruderLine> intruders(const json& input) {
  if (!input.contains("intruders")) throw LineError{"intruders", "missing"};
  const json& list = input["intruders"];
  if (!list.is_array()) throw LineError{"intruders", "expected an array, got " + typeOf(list)};
  std::vector<IntruderLine> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "intruders[" + std::to_string(i) + "]";
    const json& item = list[i];
    if (!item.is_object()) throw LineError{path, "expected an object, got " + typeOf(item)};
    checkKeys(item, path, {"id", "position_m", "velocity_mps"});
    if (!item.contains("id")) throw LineError{path + ".id", "missing"};
    if (!item["id"].is_string()) throw LineError{path + ".id", "expected a string, got " + typeOf(item["id"])};
    IntruderLine b;
    b.id = item["id"].get<std::string>();
    // Ids name the intruders in the answer (priority, most_urgent) and a session's tracks: one id, one intruder.
    for (const IntruderLine& earlier : out)
      if (earlier.id == b.id) throw LineError{path + ".id", "\"" + b.id + "\" appears twice"};
    b.position_m = vec3(item, path, "position_m", kPositionBound);
    b.velocity_mps = vec3(item, path, "velocity_mps", kSpeedBound);
    out.push_back(b);
  }
  return out;
}

/// The line's `params` (ES's avoidance parameters, degrees where the key says so), validated; defaults without it.
/// params.well_clear and params.alerting: the JSON objects read by the scenario file's readers (JSON is YAML's flow
/// style: one reader of their meaning), a bad one a LineError naming the field (io/well_clear_yaml.cpp).
void readWellClear(const json& j, const std::string& field, core::WellClearVolume& volume, core::WellClearVolume& nmac);
void readAlerting(const json& j, const std::string& field, core::AlertingParams& out);

inline core::AvoidanceParams avoidanceParams(const json& input) {
  core::AvoidanceParams p;
  p.climb_max_rad = degToRad(30.0);
  p.dive_max_rad = degToRad(30.0);
  if (!input.contains("params")) return p;
  const json& j = object(input, "", "params");
  checkKeys(j, "params",
            {"r_safe_m", "c_r", "mode", "climb_max_deg", "dive_max_deg", "protect_approaching", "tangency_tolerance_m",
             "lookahead_s", "well_clear", "alerting"});
  if (j.contains("r_safe_m")) {
    p.r_safe_m = number(j["r_safe_m"], "params.r_safe_m", kSafetyRadiusBound);
    if (!(p.r_safe_m > 0.0)) throw LineError{"params.r_safe_m", "must be > 0, got " + detail::num(p.r_safe_m)};
  }
  if (j.contains("c_r")) {
    p.c_r = number(j["c_r"], "params.c_r", kAlertFactorBound);
    if (!(p.c_r >= 0.0)) throw LineError{"params.c_r", "must be >= 0, got " + detail::num(p.c_r)};
  }
  if (j.contains("mode")) {
    const json& m = j["mode"];
    if (!m.is_string()) throw LineError{"params.mode", "expected a string, got " + typeOf(m)};
    const std::string s = m.get<std::string>();
    if (s == "auto") p.mode = core::ModePolicy::kAuto;
    else if (s == "horizontal") p.mode = core::ModePolicy::kHorizontal;
    else if (s == "vertical") p.mode = core::ModePolicy::kVertical;
    else if (s == "combined") p.mode = core::ModePolicy::kCombined;
    else throw LineError{"params.mode", "\"" + s + "\" is not one of auto | horizontal | vertical | combined"};
  }
  for (const char* key : {"climb_max_deg", "dive_max_deg"}) {
    if (!j.contains(key)) continue;
    const std::string field = std::string("params.") + key;
    const double deg = number(j[key], field);
    if (!(deg > 0.0 && deg < 90.0)) throw LineError{field, "must be in (0, 90), got " + detail::num(deg)};
    (std::string(key) == "climb_max_deg" ? p.climb_max_rad : p.dive_max_rad) = degToRad(deg);
  }
  if (j.contains("protect_approaching")) {
    const json& b = j["protect_approaching"];
    if (!b.is_boolean()) throw LineError{"params.protect_approaching", "expected a boolean, got " + typeOf(b)};
    p.protect_approaching = b.get<bool>();
  }
  if (j.contains("lookahead_s")) {
    p.lookahead_s = number(j["lookahead_s"], "params.lookahead_s", kDurationBound);
    if (!(p.lookahead_s >= 0.0)) throw LineError{"params.lookahead_s", "must be >= 0 (0: unlimited), got " + detail::num(p.lookahead_s)};
  }
  if (j.contains("tangency_tolerance_m")) {
    p.tangency_tolerance_m = number(j["tangency_tolerance_m"], "params.tangency_tolerance_m");
    if (!(p.tangency_tolerance_m >= 0.0))
      throw LineError{"params.tangency_tolerance_m", "must be >= 0, got " + detail::num(p.tangency_tolerance_m)};
  }
  // The one rule between two fields, named by the field the line gave (AvoidanceParams::validate would name
  // tangency_tolerance_m, which the line may not hold).
  if (!(p.tangency_tolerance_m < p.r_safe_m)) {
    const bool tolerance_given = j.contains("tangency_tolerance_m");
    throw LineError{tolerance_given ? "params.tangency_tolerance_m" : "params.r_safe_m",
                    tolerance_given ? "must be below r_safe_m (" + detail::num(p.r_safe_m) + "), got " +
                                          detail::num(p.tangency_tolerance_m)
                                    : "must exceed tangency_tolerance_m (" + detail::num(p.tangency_tolerance_m) +
                                          "), got " + detail::num(p.r_safe_m)};
  }
  try {
    p.validate();  // every rule is checked above, field by field; this is the backstop
  } catch (const std::invalid_argument& e) {
    throw LineError{"params", e.what()};
  }
  return p;
}

}  // namespace deconflict::io::line
