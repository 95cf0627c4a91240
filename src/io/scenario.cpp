// Scenario YAML -> sim::Scenario. Every value is checked as it is read, so an error names the line of the
// offending key; the validate() functions of the lower layers run afterwards as a second net.
#include <deconflict/io/scenario.hpp>

#include <deconflict/io/world.hpp>
#include <deconflict/strategies/registry.hpp>

#include "sensing_fields.hpp"
#include "yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <set>
#include <stdexcept>
#include <string_view>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace deconflict::io {

namespace {
std::string formatError(const std::string& file, int line, const std::string& key, const std::string& what) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + what;
}
}  // namespace

ScenarioError::ScenarioError(const std::string& file, int line, const std::string& key, const std::string& what)
    : std::runtime_error(formatError(file, line, key, what)), file_(file), line_(line), key_(key), message_(what) {}

namespace {

using yaml::join;
using yaml::kindOf;
using yaml::lineOf;
using yaml::Map;
using yaml::num;
using yaml::Reader;
using yaml::Value;

}  // namespace

namespace yaml {

void readLimits(const Reader& r, const Value& v, model::FixedWingLimits& lim) {
  const Map m(r, v,
              {"turn_rate_max_deg_s", "elevation_rate_max_deg_s", "bank_max_deg", "climb_max_deg", "dive_max_deg",
               "speed_min_mps", "speed_max_mps", "acceleration_max_mps2", "t_phi_s", "t_theta_s"});
  if (auto* e = m.find("turn_rate_max_deg_s")) lim.turn_rate_max_rad_s = degToRad(r.inRange(*e, 0.0, 360.0));
  if (auto* e = m.find("elevation_rate_max_deg_s")) lim.elevation_rate_max_rad_s = degToRad(r.inRange(*e, 0.0, 360.0));
  if (auto* e = m.find("bank_max_deg")) {
    const double x = r.number(*e);
    r.check(x > 0.0 && x < 90.0, *e, "must be in (0, 90), got " + num(x));
    lim.bank_max_rad = degToRad(x);
  }
  if (auto* e = m.find("climb_max_deg")) lim.climb_max_rad = degToRad(r.inRange(*e, 0.0, 90.0));
  if (auto* e = m.find("dive_max_deg")) lim.dive_max_rad = degToRad(r.inRange(*e, 0.0, 90.0));
  if (auto* e = m.find("speed_min_mps")) lim.speed_min_mps = r.positive(*e, kSpeedBound);
  if (auto* e = m.find("speed_max_mps")) {
    lim.speed_max_mps = r.positive(*e, kSpeedBound);
    r.check(lim.speed_max_mps >= lim.speed_min_mps, *e,
            "must be >= speed_min_mps (" + num(lim.speed_min_mps) + "), got " + num(lim.speed_max_mps));
  } else if (auto* e_min = m.find("speed_min_mps")) {
    r.check(lim.speed_max_mps >= lim.speed_min_mps, *e_min,
            "must be <= speed_max_mps (" + num(lim.speed_max_mps) + "), got " + num(lim.speed_min_mps));
  }
  if (auto* e = m.find("acceleration_max_mps2")) lim.acceleration_max_mps2 = r.positive(*e, kAccelerationBound);
  if (auto* e = m.find("t_phi_s")) lim.t_phi_s = r.nonNegative(*e, kDurationBound);
  if (auto* e = m.find("t_theta_s")) lim.t_theta_s = r.nonNegative(*e, kDurationBound);
  try {
    lim.validate();
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
}

void readSensing(const Reader& r, const Value& v, double t_sam_s, sim::Sensing& out) {
  static const std::vector<const char*> kKnown = [] {
    std::vector<const char*> k{"preset"};
    for (const io::detail::SensingField& f : io::detail::kSensingFields) k.push_back(f.key);
    return k;
  }();
  const Map m(r, v, kKnown);
  if (auto* e = m.find("preset")) {
    try {
      out = sensingPresetOrThrow(r.string(*e));
    } catch (const std::invalid_argument& ex) {
      r.fail(*e, ex.what());
    }
  }
  for (const io::detail::SensingField& f : io::detail::kSensingFields) {
    const Value* e = m.find(f.key);
    if (e == nullptr) continue;
    const std::string_view key(f.key);
    const bool is_probability = key.ends_with("_probability");
    const double x = r.nonNegative(*e);
    if (is_probability) r.check(x < 1.0, *e, "must be in [0, 1), got " + num(x));
    out.*f.value = x;
  }
  try {
    out.validate(t_sam_s);
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
}

void readWind(const Reader& r, const Value& v, sim::Wind& out) {
  const Map m(r, v, {"velocity_mps", "gust_sigma_h_mps", "gust_sigma_v_mps", "gust_correlation_s", "gust_step_s"});
  if (auto* e = m.find("velocity_mps")) out.velocity_mps = r.vec3(*e);
  if (auto* e = m.find("gust_sigma_h_mps")) out.gust_sigma_h_mps = r.nonNegative(*e);
  if (auto* e = m.find("gust_sigma_v_mps")) out.gust_sigma_v_mps = r.nonNegative(*e);
  if (auto* e = m.find("gust_correlation_s")) out.gust_correlation_s = r.positive(*e);
  if (auto* e = m.find("gust_step_s")) out.gust_step_s = r.positive(*e);
  try {
    out.validate();
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
}

void readAvoidance(const Reader& r, const Value& v, core::GuidanceParams& g, bool radius_required) {
  const Map m(r, v,
              {"r_safe_m", "c_r", "mode", "after_avoidance", "protect_approaching", "tangency_tolerance_m",
               "align_heading_tol_deg", "align_elevation_tol_deg", "recovery_horizon_s", "track_lookahead_s",
               "lookahead_s"});
  if (radius_required || m.find("r_safe_m")) g.avoidance.r_safe_m = r.positive(m.require("r_safe_m"), kSafetyRadiusBound);
  if (radius_required || m.find("c_r")) g.avoidance.c_r = r.nonNegative(m.require("c_r"), kAlertFactorBound);
  if (auto* e = m.find("mode")) {
    static constexpr core::ModePolicy kModes[] = {core::ModePolicy::kAuto, core::ModePolicy::kHorizontal,
                                                  core::ModePolicy::kVertical, core::ModePolicy::kCombined};
    g.avoidance.mode = kModes[r.choice(*e, {"auto", "horizontal", "vertical", "combined"})];
  }
  if (auto* e = m.find("after_avoidance"))
    g.after_avoidance = r.choice(*e, {"hold", "resume_plan"}) == 0 ? core::AfterAvoidance::kHold
                                                                    : core::AfterAvoidance::kResumePlan;
  if (auto* e = m.find("protect_approaching")) g.avoidance.protect_approaching = r.boolean(*e);
  if (auto* e = m.find("tangency_tolerance_m")) g.avoidance.tangency_tolerance_m = r.nonNegative(*e);
  if (auto* e = m.find("lookahead_s")) g.avoidance.lookahead_s = r.nonNegative(*e, kDurationBound);
  if (auto* e = m.find("align_heading_tol_deg")) g.align_heading_tol_rad = degToRad(r.inRange(*e, 0.0, 180.0));
  if (auto* e = m.find("align_elevation_tol_deg")) g.align_elevation_tol_rad = degToRad(r.inRange(*e, 0.0, 90.0));
  if (auto* e = m.find("recovery_horizon_s")) g.recovery_horizon_s = r.positive(*e, kDurationBound);
  if (auto* e = m.find("track_lookahead_s")) g.track_lookahead_s = r.nonNegative(*e, kDurationBound);
}

void checkTimeSteps(const Reader& r, const Map& m, double dt_s, double t_sam_s) {
  // dt must divide t_sam into a whole number of steps (docs/design.md section 5.4: decisions every t_sam, integration every dt).
  const Value& where = m.find("dt_s") ? *m.find("dt_s") : (m.find("t_sam_s") ? *m.find("t_sam_s") : m.self());
  const double ratio = t_sam_s / dt_s;
  const double whole = std::round(ratio);
  const std::string rule = "dt_s (" + num(dt_s) + ") must divide t_sam_s (" + num(t_sam_s) +
                           ") into a whole number of steps, got " + num(ratio);
  r.check(whole >= 1.0 && std::abs(ratio - whole) <= 1e-9 * whole, where, rule);
}

void deriveGuidance(const model::FixedWingLimits& lim, double t_sam_s, core::GuidanceParams& g) {
  // The ES climb / dive limits and the recovery turn-rate limit follow the model limits.
  g.avoidance.climb_max_rad = lim.climb_max_rad;
  g.avoidance.dive_max_rad = lim.dive_max_rad;
  g.turn_rate_max_rad_s = lim.turn_rate_max_rad_s;
  g.t_sam_s = t_sam_s;
}

void completeGuidance(const Reader& r, const Value& where, const model::FixedWingLimits& lim, double t_sam_s,
                      core::GuidanceParams& g) {
  deriveGuidance(lim, t_sam_s, g);
  try {
    g.validate();
  } catch (const std::invalid_argument& ex) {
    r.fail(where, ex.what());
  }
}

namespace {
// A choice's word: a letter, then letters, digits, '-' and '_' (rules-of-the-air); no number is one.
bool isWord(const std::string& s) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  const std::string lower = [&] {
    std::string l = s;
    for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  }();
  return lower != "inf" && lower != "nan" && lower != "infinity";
}
}  // namespace

sim::ParameterValue parameterValue(const Reader& r, const Value& v) {
  // A flag may be given as true / false; whether the key takes one is the strategy's to say (checkStrategy).
  // A word that is not a number is a choice (right_of_way: rules-of-the-air); whether the key takes one is the
  // strategy's to say too (a number's key refuses it, naming it).
  if (r.isBoolean(v)) return r.boolean(v);
  if (v.node.IsScalar() && isWord(v.node.Scalar())) return r.string(v);
  return r.number(v);
}

void readStrategyParams(const Reader& r, const Value& v, sim::StrategyParams& out) {
  if (!v.node.IsMap()) r.fail(v, "expected a mapping of strategy name to parameters, got " + kindOf(v.node));
  std::set<std::string> seen;
  for (auto it = v.node.begin(); it != v.node.end(); ++it) {
    const std::string name = it->first.IsScalar() ? it->first.Scalar() : "?";
    const Value sv{it->second, join(v.path, name), lineOf(it->first, v.line)};
    r.check(seen.insert(name).second, sv, "duplicate key");
    if (!sv.node.IsMap()) r.fail(sv, "expected a mapping of parameter name to value, got " + kindOf(sv.node));
    auto& params = out[name];
    for (auto p = sv.node.begin(); p != sv.node.end(); ++p) {
      const std::string key = p->first.IsScalar() ? p->first.Scalar() : "?";
      const Value pv{p->second, join(sv.path, key), lineOf(p->first, sv.line)};
      r.check(params.find(key) == params.end(), pv, "duplicate key");
      params[key] = parameterValue(r, pv);
    }
  }
}

void readOwnshipFields(const Reader& r, const Map& m, const model::FixedWingLimits& lim, const Value* limits_value,
                       sim::OwnshipSpec& own) {
  const Value& v = m.self();
  if (auto* e = m.find("id")) own.id = r.identifier(*e);
  own.position_m = r.vec3(m.require("position_m"), kPositionBound);
  const Value& vel = m.require("velocity_mps");
  own.velocity_mps = r.vec3(vel, kSpeedBound);
  const double speed = own.velocity_mps.norm();
  r.check(speed > 0.0, vel, "speed must be > 0, got 0");
  const std::string limits_where = limits_value ? "limits" : "the default limits";
  // A file states a velocity to its writer's decimals (io writes 6, the swarm's scenario.yaml among them), so a
  // speed within kWrittenSpeedTolerance_mps of a limit is that limit written out, not a speed outside the envelope.
  constexpr double kWrittenSpeedTolerance_mps = 1e-6;
  r.check(speed >= lim.speed_min_mps - kWrittenSpeedTolerance_mps && speed <= lim.speed_max_mps + kWrittenSpeedTolerance_mps, vel,
          "speed " + num(speed) + " m/s is outside [speed_min_mps, speed_max_mps] = [" + num(lim.speed_min_mps) +
              ", " + num(lim.speed_max_mps) + "] of " + limits_where);
  // ... and is loaded as that limit, so that the scenario's own check (sim::Scenario::validate) and the model see a
  // speed inside the envelope: the direction kept, the norm put on the limit (a last ulp or two of rounding
  // stepped over, towards the inside).
  const double limit = std::clamp(speed, lim.speed_min_mps, lim.speed_max_mps);
  if (limit != speed) {
    own.velocity_mps *= limit / speed;
    const double inward = limit == lim.speed_min_mps ? 2.0 : 0.0;
    for (int i = 0; i < 4 && (own.velocity_mps.norm() < lim.speed_min_mps || own.velocity_mps.norm() > lim.speed_max_mps); ++i)
      own.velocity_mps *= std::nextafter(1.0, inward);
  }
  const double elevation = elevationOf(own.velocity_mps);
  r.check(elevation <= lim.climb_max_rad && -elevation <= lim.dive_max_rad, vel,
          "elevation " + num(radToDeg(elevation)) + " deg is outside [-dive_max_deg, climb_max_deg] = [" +
              num(-radToDeg(lim.dive_max_rad)) + ", " + num(radToDeg(lim.climb_max_rad)) + "] of " + limits_where);
  if (auto* e = m.find("heading_rate_rad_s")) {
    own.heading_rate_rad_s = r.number(*e, kTurnRateBound);
    r.check(std::abs(own.heading_rate_rad_s) <= lim.turn_rate_max_rad_s, *e,
            "|heading rate| " + num(std::abs(own.heading_rate_rad_s)) + " rad/s exceeds turn_rate_max_deg_s (" +
                num(lim.turn_rate_max_rad_s) + " rad/s) of " + limits_where);
  }
  try {
    (void)own.plan();
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
}

sim::IntruderSpec readIntruderFields(const Reader& r, const Map& m) {
  const Value& v = m.self();
  sim::IntruderSpec spec;
  spec.id = r.identifier(m.require("id"));
  spec.motion.position_m = r.vec3(m.require("position_m"), kPositionBound);
  spec.motion.velocity_mps = r.vec3(m.require("velocity_mps"), kSpeedBound);
  if (auto* e = m.find("heading_rate_rad_s")) spec.motion.heading_rate_rad_s = r.number(*e, kTurnRateBound);
  if (auto* e = m.find("acceleration_mps2")) spec.motion.acceleration_mps2 = r.vec3(*e, kAccelerationBound);
  if (auto* e = m.find("acceleration_period_s")) spec.motion.acceleration_period_s = r.positive(*e, kDurationBound);
  if (auto* e = m.find("acceleration_knots_mps2")) {
    if (!e->node.IsSequence()) r.fail(*e, "expected a list of [ax, ay, az] knots, got " + kindOf(e->node));
    for (std::size_t k = 0; k < e->node.size(); ++k) {
      const Value kv{e->node[k], e->path + "[" + std::to_string(k) + "]", lineOf(e->node[k], e->line)};
      spec.motion.acceleration_knots_mps2.push_back(r.vec3(kv, kAccelerationBound));
    }
  }
  if (auto* e = m.find("acceleration_knot_interval_s"))
    spec.motion.acceleration_knot_interval_s = r.positive(*e, kDurationBound);
  try {
    spec.motion.validate();
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
  return spec;
}

}  // namespace yaml

namespace {

void readOwnship(const Reader& r, const Value& v, const model::FixedWingLimits& lim, const Value* limits_value,
                 sim::OwnshipSpec& own) {
  yaml::readOwnshipFields(r, Map(r, v, {"id", "position_m", "velocity_mps", "heading_rate_rad_s"}), lim, limits_value,
                          own);
}

sim::IntruderSpec readIntruder(const Reader& r, const Value& v) {
  return yaml::readIntruderFields(
      r, Map(r, v,
             {"id", "position_m", "velocity_mps", "heading_rate_rad_s", "acceleration_mps2", "acceleration_period_s",
              "acceleration_knots_mps2", "acceleration_knot_interval_s"}));
}

/// Builds the strategy to surface unknown names and parameters now, at the line that names them.
void checkStrategy(const Reader& r, const Value& v, const std::string& name, const sim::Scenario& s) {
  try {
    (void)strategies::makeStrategy(name, s);
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
}

LoadedScenario readScenario(const YAML::Node& root, const Reader& r) {
  LoadedScenario out;
  sim::Scenario& s = out.scenario;
  const Value top{root, "", 1};
  if (!root.IsMap()) r.fail(top, "expected a mapping of scenario keys at the top level, got " + kindOf(root));
  const Map m(r, top,
              {"name", "description", "duration_s", "dt_s", "t_sam_s", "seed", "strategy", "avoidance", "limits",
               "ownship", "intruders", "strategy_params", "sensing", "wind", "aircraft", "traffic",
               "well_clear", "alerting"});

  s.name = r.identifier(m.require("name"));
  if (auto* e = m.find("description")) out.description = r.string(*e);
  s.duration_s = r.positive(m.require("duration_s"), kDurationBound);
  if (auto* e = m.find("dt_s")) s.dt_s = r.positive(*e, kDurationBound);
  if (auto* e = m.find("t_sam_s")) s.t_sam_s = r.positive(*e, kDurationBound);
  yaml::checkTimeSteps(r, m, s.dt_s, s.t_sam_s);
  r.check(s.duration_s >= s.t_sam_s, m.require("duration_s"),
          "must be >= t_sam_s (" + num(s.t_sam_s) + "), got " + num(s.duration_s));
  if (auto* e = m.find("seed")) s.seed = r.unsignedInteger(*e);
  if (auto* e = m.find("strategy")) out.strategy = r.string(*e);

  const Value* limits_value = m.find("limits");
  if (limits_value) yaml::readLimits(r, *limits_value, s.limits);
  yaml::readAvoidance(r, m.require("avoidance"), s.guidance, true);
  yaml::completeGuidance(r, m.require("avoidance"), s.limits, s.t_sam_s, s.guidance);

  // Either an `aircraft:` list (aircraft_yaml.cpp) or `ownship:` + `intruders:`.
  const Value* aircraft = m.find("aircraft");
  if (aircraft) {
    for (const char* key : {"ownship", "intruders"}) {
      if (auto* e = m.find(key)) r.fail(*e, "cannot be given with an aircraft: list (give each aircraft there)");
    }
    yaml::readAircraftList(r, *aircraft, limits_value, s);
  }
  if (auto* e = m.find("traffic")) yaml::readTrafficSettings(r, *e, s.traffic);
  if (!aircraft) readOwnship(r, m.require("ownship"), s.limits, limits_value, s.ownship);

  // No intruder (the key left out, or []) is a plan flown alone: nothing to avoid, d_min null in the summary. With
  // an aircraft: list the intruders are its scripted aircraft, read there.
  const Value* intruders_value = aircraft ? nullptr : m.find("intruders");
  const Value intruders = intruders_value ? *intruders_value : Value{YAML::Node(YAML::NodeType::Sequence), "intruders", 1};
  if (!intruders.node.IsSequence()) r.fail(intruders, "expected a list of intruders, got " + kindOf(intruders.node));
  std::set<std::string> ids{s.ownship.id};
  for (std::size_t i = 0; i < intruders.node.size(); ++i) {
    const YAML::Node n = intruders.node[i];
    const Value iv{n, intruders.path + "[" + std::to_string(i) + "]", lineOf(n, intruders.line)};
    sim::IntruderSpec spec = readIntruder(r, iv);
    if (!ids.insert(spec.id).second) {
      const Map im(r, iv, {"id", "position_m", "velocity_mps", "heading_rate_rad_s", "acceleration_mps2",
                           "acceleration_period_s", "acceleration_knots_mps2", "acceleration_knot_interval_s"});
      r.fail(im.require("id"), "\"" + spec.id + "\" is already used by another UAV of the scenario");
    }
    s.intruders.push_back(std::move(spec));
  }

  if (auto* e = m.find("strategy_params")) yaml::readStrategyParams(r, *e, s.strategy_params);
  if (auto* e = m.find("sensing")) yaml::readSensing(r, *e, s.t_sam_s, s.sensing);
  if (auto* e = m.find("wind")) yaml::readWind(r, *e, s.wind);
  if (auto* e = m.find("well_clear")) yaml::readWellClear(r, *e, s.well_clear, s.nmac);
  if (auto* e = m.find("alerting")) yaml::readAlerting(r, *e, s.alerting);

  try {
    s.validate();
  } catch (const std::invalid_argument& ex) {
    r.fail(top, ex.what());
  }
  checkStrategy(r, m.find("strategy") ? *m.find("strategy") : top, out.strategy, s);
  if (aircraft) yaml::checkAircraftStrategies(r, *aircraft, s, out.strategy);
  if (auto* e = m.find("strategy_params")) {
    for (auto it = e->node.begin(); it != e->node.end(); ++it) {
      const std::string name = it->first.Scalar();
      checkStrategy(r, Value{it->second, join(e->path, name), lineOf(it->first, e->line)}, name, s);
    }
  }
  return out;
}

}  // namespace

LoadedScenario loadScenario(const std::filesystem::path& path) {
  const std::string file = path.string();
  LoadedScenario out = readScenario(yaml::loadFile(file), Reader(file));
  out.path = path;
  return out;
}

LoadedScenario loadScenarioText(const std::string& yaml_text, const std::string& source) {
  return readScenario(yaml::loadText(yaml_text, source), Reader(source));
}

std::filesystem::path findScenarioFile(const std::filesystem::path& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> starts;
  starts.push_back(fs::current_path(ec));
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) starts.push_back(exe.parent_path());
  for (fs::path dir : starts) {
    for (; !dir.empty(); dir = dir.parent_path()) {
      const fs::path candidate = dir / "scenarios" / relative;
      if (fs::exists(candidate, ec)) return candidate;
      if (dir == dir.parent_path()) break;
    }
  }
  return {};
}

std::filesystem::path findPaperScenarios() { return findScenarioFile("paper/case1.yaml").parent_path(); }

std::string encounterModelFileOrDefault(const std::string& given) {
  if (!given.empty()) return given;
  const std::filesystem::path found = findScenarioFile("encounters/default.yaml");
  if (found.empty()) {
    throw std::runtime_error("scenarios/encounters/default.yaml not found above the current directory or the "
                             "executable; pass --model");
  }
  return found.string();
}

}  // namespace deconflict::io
