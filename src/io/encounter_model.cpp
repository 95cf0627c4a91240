// Encounter-model YAML -> encounters::EncounterModel, and an encounter -> scenario YAML. Errors name the file,
// the line and the key, as the scenario loader's do.
#include <deconflict/io/encounter_model.hpp>
#include <deconflict/io/strategy_params.hpp>
#include <deconflict/io/world.hpp>

#include "yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>

namespace deconflict::io {

namespace {

using encounters::EncounterModel;
using encounters::Range;

using yaml::lineOf;
using yaml::Map;
using yaml::num;
using yaml::Reader;
using Node = yaml::Value;

double probability(const Reader& r, const Node& v) {
  const double x = r.number(v);
  r.check(x >= 0.0 && x <= 1.0, v, "must be in [0, 1], got " + num(x));
  return x;
}

/// A number (a constant) or [lo, hi] with lo <= hi, each within `bound` (in the file's unit) when one is given;
/// `scale` converts to SI (degrees). Fractions and angles have tighter rules of their own (EncounterModel::validate).
Range range(const Reader& r, const Node& v, const Bound* bound = nullptr, double scale = 1.0) {
  const auto read = [&](const Node& n) { return (bound ? r.number(n, *bound) : r.number(n)) * scale; };
  if (v.node.IsSequence()) {
    if (v.node.size() != 2) r.fail(v, "expected [lo, hi], got " + std::to_string(v.node.size()) + " elements");
    const Node lo{v.node[0], v.path + "[0]", lineOf(v.node[0], v.line)};
    const Node hi{v.node[1], v.path + "[1]", lineOf(v.node[1], v.line)};
    const Range out{read(lo), read(hi)};
    r.check(out.lo <= out.hi, v, "lo " + num(out.lo / scale) + " must be <= hi " + num(out.hi / scale));
    return out;
  }
  const double x = read(v);
  return {x, x};
}

std::vector<double> weights(const Reader& r, const Node& v) {
  if (!v.node.IsSequence() || v.node.size() == 0) r.fail(v, "expected a non-empty list of weights");
  std::vector<double> w;
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const Node e{v.node[i], v.path + "[" + std::to_string(i) + "]", lineOf(v.node[i], v.line)};
    w.push_back(r.nonNegative(e));
  }
  return w;
}

constexpr double kDeg = kPi / 180.0;

}  // namespace

EncounterModel loadEncounterModel(const std::filesystem::path& path) {
  const std::string file = path.string();
  const Reader r(file);
  const YAML::Node root = yaml::loadFile(file);
  EncounterModel m;
  const Node top{root, "", 1};
  const Map t(r, top,
              {"name", "description", "duration_s", "t_sam_s", "r_safe_m", "c_r", "r_collision_fraction", "ownship",
               "intruders", "motion", "limits", "sensing", "wind", "well_clear", "alerting", "lookahead_s",
               "strategy_params"});
  if (auto* e = t.find("name")) {
    m.name = r.string(*e);
  }
  if (auto* e = t.find("duration_s")) m.duration_s = r.positive(*e, kDurationBound);
  if (auto* e = t.find("t_sam_s")) m.t_sam_s = r.positive(*e, kDurationBound);
  if (auto* e = t.find("r_safe_m")) m.r_safe_m = range(r, *e, &kSafetyRadiusBound);
  if (auto* e = t.find("c_r")) m.c_r = range(r, *e, &kAlertFactorBound);
  if (auto* e = t.find("r_collision_fraction")) m.r_collision_fraction = probability(r, *e);
  if (auto* e = t.find("lookahead_s")) m.lookahead_s = r.nonNegative(*e, kDurationBound);
  if (auto* o = t.find("ownship")) {
    const Map om(r, *o, {"speed_mps", "turn_probability", "turn_rate_deg_s", "climb_probability", "climb_deg"});
    if (auto* e = om.find("speed_mps")) m.own_speed_mps = range(r, *e, &kSpeedBound);
    if (auto* e = om.find("turn_probability")) m.own_turn_probability = probability(r, *e);
    if (auto* e = om.find("turn_rate_deg_s")) m.own_turn_rate_rad_s = range(r, *e, &detail::kTurnRateDegBound, kDeg);
    if (auto* e = om.find("climb_probability")) m.own_climb_probability = probability(r, *e);
    if (auto* e = om.find("climb_deg")) m.own_climb_rad = range(r, *e, nullptr, kDeg);
  }
  if (auto* i = t.find("intruders")) {
    const Map im(r, *i,
                 {"count_weights", "t_ca_s", "horizontal_miss_fraction", "vertical_miss_fraction", "miss_min_fraction",
                  "miss_max_fraction", "plan_clearance_min_fraction", "speed_mps", "encounter_angle_deg", "climb_deg", "min_initial_range_factor", "speed_limits_mps"});
    if (auto* e = im.find("count_weights")) {
      m.intruder_count_weights = weights(r, *e);
      if (m.intruder_count_weights.size() > encounters::kMaxIntruders) {
        r.fail(*e, "at most " + std::to_string(encounters::kMaxIntruders) + " intruders");
      }
    }
    if (auto* e = im.find("t_ca_s")) m.t_ca_s = range(r, *e, &kDurationBound);
    if (auto* e = im.find("horizontal_miss_fraction")) m.horizontal_miss_fraction = range(r, *e);
    if (auto* e = im.find("vertical_miss_fraction")) m.vertical_miss_fraction = range(r, *e);
    if (auto* e = im.find("miss_min_fraction")) m.miss_min_fraction = r.nonNegative(*e);
    if (auto* e = im.find("miss_max_fraction")) m.miss_max_fraction = r.nonNegative(*e);
    if (auto* e = im.find("plan_clearance_min_fraction")) m.plan_clearance_min_fraction = r.nonNegative(*e);
    if (auto* e = im.find("speed_mps")) m.intruder_speed_mps = range(r, *e, &kSpeedBound);
    if (auto* e = im.find("encounter_angle_deg")) m.encounter_angle_rad = range(r, *e, nullptr, kDeg);
    if (auto* e = im.find("climb_deg")) m.intruder_climb_rad = range(r, *e, nullptr, kDeg);
    if (auto* e = im.find("min_initial_range_factor")) m.min_initial_range_factor = r.number(*e);
    if (auto* e = im.find("speed_limits_mps")) m.intruder_speed_limits_mps = range(r, *e, &kSpeedBound);
  }
  if (auto* mo = t.find("motion")) {
    const Map mm(r, *mo, {"weights", "constant_acceleration", "paper", "constant_turn", "random_jerk"});
    if (auto* w = mm.find("weights")) {
      const Map wm(r, *w, {"none", "constant_acceleration", "paper", "constant_turn", "random_jerk"});
      for (std::size_t k = 0; k < encounters::kMotionTypeCount; ++k) {
        const std::string key(encounters::toString(static_cast<encounters::MotionType>(k)));
        if (auto* e = wm.find(key)) {
          m.motion_weights[k] = r.number(*e);
          if (m.motion_weights[k] < 0.0) r.fail(*e, "must be >= 0, got " + num(m.motion_weights[k]));
        }
      }
    }
    if (auto* c = mm.find("constant_acceleration")) {
      const Map cm(r, *c, {"along_mps2"});
      if (auto* e = cm.find("along_mps2")) m.along_acceleration_mps2 = range(r, *e, &kAccelerationBound);
    }
    if (auto* c = mm.find("paper")) {
      const Map cm(r, *c, {"amplitude_mps2", "vertical_fraction", "period_s"});
      if (auto* e = cm.find("amplitude_mps2")) m.paper_amplitude_mps2 = range(r, *e, &kAccelerationBound);
      if (auto* e = cm.find("vertical_fraction")) m.paper_vertical_fraction = probability(r, *e);
      if (auto* e = cm.find("period_s")) m.paper_period_s = r.positive(*e, kDurationBound);
    }
    if (auto* c = mm.find("constant_turn")) {
      const Map cm(r, *c, {"turn_rate_deg_s"});
      if (auto* e = cm.find("turn_rate_deg_s")) m.turn_rate_rad_s = range(r, *e, &detail::kTurnRateDegBound, kDeg);
    }
    if (auto* c = mm.find("random_jerk")) {
      const Map cm(r, *c, {"knot_interval_s", "acceleration_max_mps2", "vertical_fraction"});
      if (auto* e = cm.find("knot_interval_s")) m.jerk_knot_interval_s = r.positive(*e, kDurationBound);
      if (auto* e = cm.find("acceleration_max_mps2")) m.jerk_acceleration_max_mps2 = r.number(*e, kAccelerationBound);
      if (auto* e = cm.find("vertical_fraction")) m.jerk_vertical_fraction = probability(r, *e);
    }
  }
  if (auto* e = t.find("limits")) yaml::readLimits(r, *e, m.limits);
  if (auto* e = t.find("sensing")) yaml::readSensing(r, *e, m.t_sam_s, m.sensing);
  if (auto* e = t.find("wind")) yaml::readWind(r, *e, m.wind);
  if (auto* e = t.find("well_clear")) yaml::readWellClear(r, *e, m.well_clear, m.nmac);
  if (auto* e = t.find("alerting")) yaml::readAlerting(r, *e, m.alerting);
  if (auto* e = t.find("strategy_params")) yaml::readStrategyParams(r, *e, m.strategy_params);
  try {
    m.validate();
  } catch (const std::invalid_argument& ex) {
    // The rules that tie several keys together (speed ranges inside their limits, t_ca inside the run, ...).
    r.fail(top, ex.what());
  }
  // Each parameter checked by its strategy, built for the model's first encounter, before anything is flown.
  if (auto* e = t.find("strategy_params")) {
    EncounterModel without = m;  // each key checked alone, not beside the others being checked
    without.strategy_params.clear();
    yaml::checkStrategyParams(r, *e, m.strategy_params, encounters::generateEncounter(without, 0, 0).scenario);
  }
  return m;
}

nlohmann::ordered_json encounterModelJson(const EncounterModel& m) {
  auto range = [](const Range& x, double scale = 1.0) { return nlohmann::ordered_json::array({x.lo / scale, x.hi / scale}); };
  nlohmann::ordered_json j;
  j["name"] = m.name;
  j["duration_s"] = m.duration_s;
  j["t_sam_s"] = m.t_sam_s;
  j["r_safe_m"] = range(m.r_safe_m);
  j["c_r"] = range(m.c_r);
  j["r_collision_fraction"] = m.r_collision_fraction;
  if (m.lookahead_s > 0.0) j["lookahead_s"] = m.lookahead_s;  // bounded only: unlimited models keep their bytes
  j["ownship"] = {{"speed_mps", range(m.own_speed_mps)},
                  {"turn_probability", m.own_turn_probability},
                  {"turn_rate_deg_s", range(m.own_turn_rate_rad_s, kDeg)},
                  {"climb_probability", m.own_climb_probability},
                  {"climb_deg", range(m.own_climb_rad, kDeg)}};
  j["intruders"] = {{"count_weights", m.intruder_count_weights},
                    {"t_ca_s", range(m.t_ca_s)},
                    {"horizontal_miss_fraction", range(m.horizontal_miss_fraction)},
                    {"vertical_miss_fraction", range(m.vertical_miss_fraction)},
                    {"miss_min_fraction", m.miss_min_fraction},
                    {"miss_max_fraction", m.miss_max_fraction},
                    {"plan_clearance_min_fraction", m.plan_clearance_min_fraction},
                    {"speed_mps", range(m.intruder_speed_mps)},
                    {"encounter_angle_deg", range(m.encounter_angle_rad, kDeg)},
                    {"climb_deg", range(m.intruder_climb_rad, kDeg)},
                    {"min_initial_range_factor", m.min_initial_range_factor},
                    {"speed_limits_mps", range(m.intruder_speed_limits_mps)}};
  nlohmann::ordered_json w;
  for (std::size_t k = 0; k < encounters::kMotionTypeCount; ++k)
    w[std::string(encounters::toString(static_cast<encounters::MotionType>(k)))] = m.motion_weights[k];
  j["motion"] = {{"weights", w},
                 {"constant_acceleration", {{"along_mps2", range(m.along_acceleration_mps2)}}},
                 {"paper", {{"amplitude_mps2", range(m.paper_amplitude_mps2)},
                            {"vertical_fraction", m.paper_vertical_fraction},
                            {"period_s", m.paper_period_s}}},
                 {"constant_turn", {{"turn_rate_deg_s", range(m.turn_rate_rad_s, kDeg)}}},
                 {"random_jerk", {{"knot_interval_s", m.jerk_knot_interval_s},
                                  {"acceleration_max_mps2", m.jerk_acceleration_max_mps2},
                                  {"vertical_fraction", m.jerk_vertical_fraction}}}};
  // Only when not the defaults, so that every existing sweep keeps its bytes.
  if (m.well_clear.kind != core::VolumeKind::kSphere || !(m.nmac == core::WellClearVolume::nmac())) {
    nlohmann::ordered_json w = wellClearJson(m.well_clear);
    if (m.well_clear.kind == core::VolumeKind::kSphere) w.erase("radius_m");  // r_safe's, drawn per encounter
    w["nmac"] = wellClearJson(m.nmac);
    j["well_clear"] = w;
  }
  if (!(m.alerting == core::AlertingParams::do365b())) j["alerting"] = alertingJson(m.alerting);
  if (!m.strategy_params.empty()) j["strategy_params"] = strategyParamsJson(m.strategy_params);
  return j;
}

std::string encounterScenarioYaml(const encounters::Encounter& e, const std::string& strategy) {
  const sim::Scenario& s = e.scenario;
  auto vec = [](const Vec3& v) {
    std::string out(1, '[');  // append, not "[" + ...: GCC 12 raises a false -Wrestrict on the latter
    out.append(num(v.x())).append(", ").append(num(v.y())).append(", ").append(num(v.z())).append("]");
    return out;
  };
  std::ostringstream y;
  y << "# Encounter " << e.index << " of seed " << e.seed << ", written by `deconflict replay`.\n";
  y << "# Doubles are shortest round-trip: loading this file gives the generated scenario bit for bit.\n";
  y << "name: " << s.name << "\n";
  y << "description: \"encounter " << e.index << " of seed " << e.seed << ":";
  for (const auto& d : e.draws) y << " " << encounters::toString(d.motion);
  y << "\"\n";
  y << "duration_s: " << num(s.duration_s) << "\n";
  y << "dt_s: " << num(s.dt_s) << "\n";
  y << "t_sam_s: " << num(s.t_sam_s) << "\n";
  y << "seed: " << s.seed << "\n";
  y << "strategy: " << strategy << "\n";
  y << "avoidance:\n";
  y << "  r_safe_m: " << num(s.guidance.avoidance.r_safe_m) << "\n";
  y << "  c_r: " << num(s.guidance.avoidance.c_r) << "\n";
  y << "  mode: " << core::toString(s.guidance.avoidance.mode) << "\n";
  y << "  after_avoidance: " << core::toString(s.guidance.after_avoidance) << "\n";
  if (s.guidance.avoidance.lookahead_s > 0.0) y << "  lookahead_s: " << num(s.guidance.avoidance.lookahead_s) << "\n";
  y << "ownship:\n";
  y << "  id: " << s.ownship.id << "\n";
  y << "  position_m: " << vec(s.ownship.position_m) << "\n";
  y << "  velocity_mps: " << vec(s.ownship.velocity_mps) << "\n";
  y << "  heading_rate_rad_s: " << num(s.ownship.heading_rate_rad_s) << "\n";
  y << "intruders:\n";
  for (const auto& b : s.intruders) {
    const model::IntruderMotion& m = b.motion;
    y << "  - id: " << b.id << "\n";
    y << "    position_m: " << vec(m.position_m) << "\n";
    y << "    velocity_mps: " << vec(m.velocity_mps) << "\n";
    y << "    heading_rate_rad_s: " << num(m.heading_rate_rad_s) << "\n";
    y << "    acceleration_mps2: " << vec(m.acceleration_mps2) << "\n";
    y << "    acceleration_period_s: " << num(m.acceleration_period_s) << "\n";
    if (!m.acceleration_knots_mps2.empty()) {
      y << "    acceleration_knot_interval_s: " << num(m.acceleration_knot_interval_s) << "\n";
      y << "    acceleration_knots_mps2:\n";
      for (const Vec3& k : m.acceleration_knots_mps2) y << "      - " << vec(k) << "\n";
    }
  }
  // The world the model flies it in, when it is not the still, perfectly seen one (nothing is written then).
  y << limitsYaml(s.limits) << sensingYaml(s.sensing) << windYaml(s.wind) << wellClearYaml(s.well_clear, s.nmac)
    << alertingYaml(s.alerting) << strategyParamsYaml(s.strategy_params);
  return y.str();
}

}  // namespace deconflict::io
