// The JSON-lines decision service: one stateless ES decision per line (docs/design.md section 6.4).
#include <deconflict/io/decide.hpp>

#include <deconflict/core/avoidance.hpp>

#include <nlohmann/json.hpp>

#include "detail.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

namespace deconflict::io {

namespace {
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

/// A bad field of the current line.
struct LineError {
  std::string field;
  std::string what;
};

using detail::join;
using detail::num;

std::string typeOf(const json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}


void checkKeys(const json& object, const std::string& path, std::initializer_list<const char*> known) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (std::find_if(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }) == known.end()) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw LineError{join(path, it.key()), "unknown field (known: " + list + ")"};
    }
  }
}

const json& object(const json& parent, const std::string& path, const char* key) {
  const std::string field = join(path, key);
  if (!parent.contains(key)) throw LineError{field, "missing"};
  const json& j = parent.at(key);
  if (!j.is_object()) throw LineError{field, "expected an object, got " + typeOf(j)};
  return j;
}

double number(const json& j, const std::string& field) {
  // nlohmann keeps an out-of-range literal such as 1e999 as infinity; JSON has no NaN.
  if (!j.is_number()) throw LineError{field, "expected a number, got " + typeOf(j)};
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw LineError{field, "must be finite, got " + num(x)};
  return x;
}

Vec3 vec3(const json& parent, const std::string& path, const char* key) {
  const std::string field = join(path, key);
  if (!parent.contains(key)) throw LineError{field, "missing"};
  const json& j = parent.at(key);
  if (!j.is_array()) throw LineError{field, "expected an array of 3 numbers, got " + typeOf(j)};
  if (j.size() != 3) throw LineError{field, "expected an array of 3 numbers, got " + std::to_string(j.size()) + " elements"};
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) v[static_cast<Eigen::Index>(i)] = number(j[i], field + "[" + std::to_string(i) + "]");
  return v;
}

core::AvoidanceParams readParams(const json& input) {
  core::AvoidanceParams p;
  p.climb_max_rad = degToRad(30.0);
  p.dive_max_rad = degToRad(30.0);
  if (!input.contains("params")) return p;
  const json& j = object(input, "", "params");
  checkKeys(j, "params",
            {"r_safe_m", "c_r", "mode", "climb_max_deg", "dive_max_deg", "protect_approaching", "tangency_tolerance_m"});
  if (j.contains("r_safe_m")) {
    p.r_safe_m = number(j["r_safe_m"], "params.r_safe_m");
    if (!(p.r_safe_m > 0.0)) throw LineError{"params.r_safe_m", "must be > 0, got " + num(p.r_safe_m)};
  }
  if (j.contains("c_r")) {
    p.c_r = number(j["c_r"], "params.c_r");
    if (!(p.c_r >= 0.0)) throw LineError{"params.c_r", "must be >= 0, got " + num(p.c_r)};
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
    if (!(deg > 0.0 && deg <= 90.0)) throw LineError{field, "must be in (0, 90], got " + num(deg)};
    (std::string(key) == "climb_max_deg" ? p.climb_max_rad : p.dive_max_rad) = degToRad(deg);
  }
  if (j.contains("protect_approaching")) {
    const json& b = j["protect_approaching"];
    if (!b.is_boolean()) throw LineError{"params.protect_approaching", "expected a boolean, got " + typeOf(b)};
    p.protect_approaching = b.get<bool>();
  }
  if (j.contains("tangency_tolerance_m")) {
    p.tangency_tolerance_m = number(j["tangency_tolerance_m"], "params.tangency_tolerance_m");
    if (!(p.tangency_tolerance_m >= 0.0))
      throw LineError{"params.tangency_tolerance_m", "must be >= 0, got " + num(p.tangency_tolerance_m)};
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw LineError{"params", e.what()};
  }
  return p;
}

std::string_view approachName(core::Approach a) {
  switch (a) {
    case core::Approach::kClosing: return "closing";
    case core::Approach::kReceding: return "receding";
    case core::Approach::kNoRelativeMotion: return "none";
  }
  return "none";
}

ojson vecJson(const Vec3& v) { return ojson::array({v.x(), v.y(), v.z()}); }

std::string errorLine(int line_number, const std::string& field, const std::string& what) {
  ojson e;
  e["error"] = "line " + std::to_string(line_number) + ": " + field + ": " + what;
  return e.dump();
}

/// nlohmann's messages start with "[json.exception.parse_error.101] "; the tag says nothing to a user.
std::string withoutTag(const std::string& what) {
  const auto close = what.find("] ");
  return what.rfind("[json.exception", 0) == 0 && close != std::string::npos ? what.substr(close + 2) : what;
}
}  // namespace

std::string decideLine(const std::string& line, int line_number) {
  if (std::all_of(line.begin(), line.end(), [](unsigned char c) { return std::isspace(c); })) return {};
  try {
    json input;
    try {
      input = json::parse(line);
    } catch (const json::parse_error& e) {
      throw LineError{"json", "not valid JSON: " + withoutTag(e.what())};
    }
    if (!input.is_object()) throw LineError{"json", "expected an object, got " + typeOf(input)};
    checkKeys(input, "", {"id", "ownship", "intruders", "params"});

    const json& own_j = object(input, "", "ownship");
    checkKeys(own_j, "ownship", {"position_m", "velocity_mps"});
    core::OwnshipState own;
    own.position_m = vec3(own_j, "ownship", "position_m");
    own.velocity_mps = vec3(own_j, "ownship", "velocity_mps");
    if (!(own.velocity_mps.norm() > 0.0)) throw LineError{"ownship.velocity_mps", "speed must be > 0, got 0"};

    if (!input.contains("intruders")) throw LineError{"intruders", "missing"};
    const json& list = input["intruders"];
    if (!list.is_array()) throw LineError{"intruders", "expected an array, got " + typeOf(list)};
    std::vector<core::IntruderState> intruders;
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "intruders[" + std::to_string(i) + "]";
      const json& item = list[i];
      if (!item.is_object()) throw LineError{path, "expected an object, got " + typeOf(item)};
      checkKeys(item, path, {"id", "position_m", "velocity_mps"});
      if (!item.contains("id")) throw LineError{path + ".id", "missing"};
      if (!item["id"].is_string()) throw LineError{path + ".id", "expected a string, got " + typeOf(item["id"])};
      ids.push_back(item["id"].get<std::string>());
      core::IntruderState s;
      s.position_m = vec3(item, path, "position_m");
      s.velocity_mps = vec3(item, path, "velocity_mps");
      intruders.push_back(s);
    }

    const core::AvoidanceParams params = readParams(input);

    std::vector<core::IntruderAssessment> assessments(intruders.size());
    std::vector<int> priority(intruders.size());
    core::Decision d;
    try {
      d = core::decide(own, intruders, params, core::SideLock{}, assessments, priority);
    } catch (const std::invalid_argument& e) {
      throw LineError{"decide", e.what()};
    }

    ojson out;
    if (input.contains("id")) out["id"] = input["id"];
    out["conflict"] = d.conflict;
    out["alert_threshold_m"] = params.alertThreshold();
    ojson list_out = ojson::array();
    for (std::size_t i = 0; i < intruders.size(); ++i) {
      const core::IntruderAssessment& a = assessments[i];
      ojson item;
      item["id"] = ids[i];
      item["tau_s"] = a.approach.tau_s;
      item["miss_m"] = a.approach.miss_m;
      item["r_res_m"] = a.r_res_m;
      item["range_m"] = a.range_m;
      item["conflict"] = a.conflict;
      item["inside"] = a.inside;
      item["approach"] = std::string(approachName(a.approach.approach));
      list_out.push_back(item);
    }
    out["intruders"] = list_out;
    ojson prio = ojson::array();
    for (std::size_t k = 0; k < d.priority_count && k < priority.size(); ++k) {
      const int i = priority[k];
      if (i >= 0 && static_cast<std::size_t>(i) < ids.size()) prio.push_back(ids[static_cast<std::size_t>(i)]);
    }
    out["priority"] = prio;
    out["most_urgent"] = d.most_urgent >= 0 && static_cast<std::size_t>(d.most_urgent) < ids.size()
                             ? ojson(ids[static_cast<std::size_t>(d.most_urgent)])
                             : ojson(nullptr);
    const core::AvoidanceCommand& c = d.command;
    ojson cmd;
    cmd["heading_rad"] = c.heading_rad;
    cmd["elevation_rad"] = c.elevation_rad;
    cmd["heading_deg"] = radToDeg(c.heading_rad);
    cmd["elevation_deg"] = radToDeg(c.elevation_rad);
    cmd["mode"] = std::string(core::toString(c.mode));
    cmd["status"] = std::string(core::toString(c.status));
    cmd["predicted_min_miss_m"] = c.predicted_min_miss_m;
    cmd["velocity_mps"] = vecJson(velocityFrom(own.velocity_mps.norm(), c.heading_rad, c.elevation_rad));
    out["command"] = cmd;
    // nlohmann prints doubles as the shortest text that reads back to the same bits: full precision.
    return out.dump();
  } catch (const LineError& e) {
    return errorLine(line_number, e.field, e.what);
  } catch (const std::exception& e) {
    return errorLine(line_number, "decide", e.what());
  }
}

}  // namespace deconflict::io
