// A scenario's `aircraft:` list and `traffic:` block (docs/swarm.md section 3): every aircraft equipped or scripted.
// Each entry is checked as it is read, so an error names the line of the offending key.
#include "yaml_reader.hpp"

#include <deconflict/io/scenario.hpp>
#include <deconflict/strategies/registry.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace deconflict::io::yaml {

namespace {

// The keys of an entry: the ownship's, the route's, the strategy's, and a scripted aircraft's motion.
constexpr const char* kEquippedKeys[] = {"id", "position_m", "velocity_mps", "heading_rate_rad_s", "waypoints_m",
                                         "speed_mps", "arrival_radius_m", "strategy", "limits", "scripted"};
constexpr const char* kScriptedKeys[] = {"id",
                                         "position_m",
                                         "velocity_mps",
                                         "heading_rate_rad_s",
                                         "acceleration_mps2",
                                         "acceleration_period_s",
                                         "acceleration_knots_mps2",
                                         "acceleration_knot_interval_s",
                                         "scripted"};

bool isScripted(const Reader& r, const Value& v) {
  if (!v.node.IsMap()) r.fail(v, "expected a mapping of aircraft keys, got " + kindOf(v.node));
  const YAML::Node flag = v.node["scripted"];
  if (!flag) return false;
  const Value fv{flag, join(v.path, "scripted"), lineOf(flag, v.line)};
  return r.boolean(fv);
}

sim::AircraftSpec readEquipped(const Reader& r, const Value& v, const sim::Scenario& s, const Value* limits_value) {
  const Map m(r, v, kEquippedKeys);
  sim::AircraftSpec a;
  a.limits = s.limits;
  const Value* own_limits = m.find("limits");
  if (own_limits) readLimits(r, *own_limits, a.limits);
  // The ownship's own checks, against this aircraft's limits.
  readOwnshipFields(r, m, a.limits, own_limits ? own_limits : limits_value, a.own);
  r.check(m.find("id") != nullptr, v, "missing required key 'id'");
  a.id = a.own.id;
  if (auto* e = m.find("waypoints_m")) {
    if (!e->node.IsSequence() || e->node.size() == 0) {
      r.fail(*e, "expected a non-empty list of [x, y, z] waypoints, got " + kindOf(e->node));
    }
    for (std::size_t k = 0; k < e->node.size(); ++k) {
      const Value w{e->node[k], e->path + "[" + std::to_string(k) + "]", lineOf(e->node[k], e->line)};
      a.own.waypoints_m.push_back(r.vec3(w, kPositionBound));
      const Vec3& before = k == 0 ? a.own.position_m : a.own.waypoints_m[k - 1];
      r.check(a.own.waypoints_m.back() != before, w,
              k == 0 ? "repeats position_m" : "repeats waypoints_m[" + std::to_string(k - 1) + "]");
    }
  }
  if (auto* e = m.find("speed_mps")) {
    r.check(!a.own.waypoints_m.empty(), *e, "is the speed of a route: give waypoints_m too");
    a.own.route_speed_mps = r.positive(*e, kSpeedBound);
    r.check(a.own.route_speed_mps >= a.limits.speed_min_mps && a.own.route_speed_mps <= a.limits.speed_max_mps, *e,
            "must be in [speed_min_mps, speed_max_mps] = [" + num(a.limits.speed_min_mps) + ", " +
                num(a.limits.speed_max_mps) + "], got " + num(a.own.route_speed_mps));
  }
  if (auto* e = m.find("arrival_radius_m")) {
    r.check(!a.own.waypoints_m.empty(), *e, "is the arrival at a route's last waypoint: give waypoints_m too");
    a.arrival_radius_m = r.positive(*e, kPositionBound);
  }
  if (auto* e = m.find("heading_rate_rad_s")) {
    r.check(a.own.waypoints_m.empty(), *e, "is the turn of a helix plan; a route (waypoints_m) has straight legs");
  }
  if (auto* e = m.find("strategy")) a.strategy = r.string(*e);
  try {
    (void)a.plan();
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
  return a;
}

sim::AircraftSpec readScripted(const Reader& r, const Value& v) {
  const Map m(r, v, kScriptedKeys);
  sim::AircraftSpec a;
  a.scripted = true;
  sim::IntruderSpec spec = readIntruderFields(r, m);
  a.id = spec.id;
  a.motion = std::move(spec.motion);
  return a;
}

}  // namespace

void readAircraftList(const Reader& r, const Value& v, const Value* limits_value, sim::Scenario& s) {
  if (!v.node.IsSequence()) r.fail(v, "expected a list of aircraft, got " + kindOf(v.node));
  std::set<std::string> ids;
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const YAML::Node n = v.node[i];
    const Value av{n, v.path + "[" + std::to_string(i) + "]", lineOf(n, v.line)};
    sim::AircraftSpec a = isScripted(r, av) ? readScripted(r, av) : readEquipped(r, av, s, limits_value);
    if (!ids.insert(a.id).second) {
      const YAML::Node id = n["id"];
      r.fail(Value{id, join(av.path, "id"), lineOf(id, av.line)},
             "\"" + a.id + "\" is already used by another aircraft of the scenario");
    }
    s.aircraft.push_back(std::move(a));
  }
  const auto first = std::find_if(s.aircraft.begin(), s.aircraft.end(), [](const auto& a) { return !a.scripted; });
  r.check(first != s.aircraft.end(), v, "at least one aircraft must be equipped (scripted: false)");
  // The ownship: the first equipped aircraft; the intruders: the scripted ones (a list with one equipped aircraft is
  // the single-ownship flight).
  s.ownship = first->own;
  s.limits = first->limits;
  s.intruders.clear();
  for (const sim::AircraftSpec& a : s.aircraft)
    if (a.scripted) s.intruders.push_back({.id = a.id, .motion = a.motion, .present_s = {}, .record_uncertainty = {}});
}

void checkAircraftStrategies(const Reader& r, const Value& v, const sim::Scenario& s,
                             const std::string& default_strategy) {
  // Each aircraft's own strategy name at its line, then the list as a whole (clairvoyant refuses several).
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const YAML::Node name = v.node[i]["strategy"];
    if (!name) continue;
    const Value nv{name, v.path + "[" + std::to_string(i) + "].strategy", lineOf(name, v.line)};
    const std::vector<std::string_view> known = strategies::strategyNames();
    if (std::find(known.begin(), known.end(), name.Scalar()) == known.end()) {
      std::string list;
      for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      r.fail(nv, "unknown strategy '" + name.Scalar() + "' (known: " + list + ")");
    }
  }
  try {
    (void)strategies::makeStrategies(s, default_strategy);
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
}

void readTrafficSettings(const Reader& r, const Value& v, sim::TrafficSettings& out) {
  const Map m(r, v, {"conflict_range_m", "max_neighbours"});
  if (auto* e = m.find("conflict_range_m")) out.conflict_range_m = r.nonNegative(*e);
  if (auto* e = m.find("max_neighbours")) out.max_neighbours = static_cast<std::size_t>(r.unsignedInteger(*e));
}

}  // namespace deconflict::io::yaml
