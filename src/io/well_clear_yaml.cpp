// The `well_clear:` and `alerting:` blocks (scenario files, encounter models, decide's params) and their JSON and
// YAML writing: the one reader of a volume's meaning, which the .conf reader feeds as well.
#include <deconflict/io/format.hpp>
#include <deconflict/io/world.hpp>

#include "json_line.hpp"
#include "yaml_reader.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace deconflict::io {

namespace {
using ojson = nlohmann::ordered_json;
ojson number(double x) { return roundedJson(x); }

// The keys of a volume, whatever the kind; readVolume refuses those that are not its kind's.
constexpr const char* kWellClearKeys[] = {"volume", "noncooperative", "radius_m", "dthr_m", "zthr_m", "dmod_m", "hmd_m",
                                          "tthr_s", "tcoa_s", "nmac"};
constexpr const char* kLevelKeys[] = {"volume", "noncooperative", "radius_m", "dthr_m", "zthr_m", "dmod_m", "hmd_m",
                                      "tthr_s", "tcoa_s", "alerting_time_s", "early_alerting_time_s"};
}  // namespace

namespace yaml {

core::WellClearVolume readVolume(const Reader& r, const Map& m, bool radius_given) {
  const Value& kind_value = m.require("volume");
  const std::size_t kind = r.choice(kind_value, {"sphere", "cylinder", "do365"});
  // Keys of another kind are refused by name, never ignored.
  const auto only = [&](std::initializer_list<const char*> allowed, const char* kind_name, const char* why) {
    for (const char* key : {"noncooperative", "radius_m", "dthr_m", "zthr_m", "dmod_m", "hmd_m", "tthr_s", "tcoa_s"}) {
      const Value* e = m.find(key);
      if (e == nullptr) continue;
      bool ok = false;
      for (const char* a : allowed) ok = ok || std::string(a) == key;
      if (!ok) r.fail(*e, std::string("not a parameter of volume ") + kind_name + why);
    }
  };
  core::WellClearVolume w;
  switch (kind) {
    case 0:
      if (radius_given) {
        only({"radius_m"}, "sphere", "");
        w = core::WellClearVolume::sphere(r.positive(m.require("radius_m")));
      } else {
        only({}, "sphere", " (its radius is avoidance.r_safe_m)");
      }
      break;
    case 1:
      only({"dthr_m", "zthr_m"}, "cylinder", "");
      w = core::WellClearVolume::cylinder(r.positive(m.require("dthr_m")), r.positive(m.require("zthr_m")));
      break;
    default: {
      only({"noncooperative", "dmod_m", "hmd_m", "zthr_m", "tthr_s", "tcoa_s"}, "do365", "");
      const Value* nc = m.find("noncooperative");
      w = nc != nullptr && r.boolean(*nc) ? core::WellClearVolume::do365NonCooperative() : core::WellClearVolume::do365();
      if (auto* e = m.find("dmod_m")) w.dmod_m = r.positive(*e);
      if (auto* e = m.find("hmd_m")) w.hmd_m = r.positive(*e);
      if (auto* e = m.find("zthr_m")) w.zthr_m = r.positive(*e);
      if (auto* e = m.find("tthr_s")) w.tthr_s = r.nonNegative(*e);
      if (auto* e = m.find("tcoa_s")) w.tcoa_s = r.nonNegative(*e);
      break;
    }
  }
  return w;
}

void readWellClear(const Reader& r, const Value& v, core::WellClearVolume& volume, core::WellClearVolume& nmac) {
  const Map m(r, v, std::span<const char* const>(kWellClearKeys));
  volume = readVolume(r, m, false);
  if (const Value* e = m.find("nmac")) {
    const Map nm(r, *e, {"dthr_m", "zthr_m"});
    nmac = core::WellClearVolume::cylinder(r.positive(nm.require("dthr_m")), r.positive(nm.require("zthr_m")));
  }
}

void readAlerting(const Reader& r, const Value& v, core::AlertingParams& out) {
  const Map m(r, v, {"lookahead_s", "hysteresis_s", "persistence_s", "m", "n", "levels"});
  // 0 is unlimited, as avoidance.lookahead_s.
  if (auto* e = m.find("lookahead_s")) {
    const double x = r.nonNegative(*e);
    out.lookahead_s = x == 0.0 ? std::numeric_limits<double>::infinity() : x;
  }
  if (auto* e = m.find("hysteresis_s")) out.hysteresis_s = r.nonNegative(*e);
  if (auto* e = m.find("persistence_s")) out.persistence_s = r.nonNegative(*e);
  const auto count = [&](const Value& e) {
    const std::uint64_t x = r.unsignedInteger(e);
    r.check(x >= 1 && x <= static_cast<std::uint64_t>(core::kMaxAlertWindow), e,
            "must be in [1, " + std::to_string(core::kMaxAlertWindow) + "], got " + std::to_string(x));
    return static_cast<int>(x);
  };
  if (auto* e = m.find("m")) out.m = count(*e);
  if (auto* e = m.find("n")) out.n = count(*e);
  if (out.m > out.n) r.fail(m.find("m") ? *m.find("m") : v, "m = " + std::to_string(out.m) + " must be <= n = " + std::to_string(out.n));
  if (const Value* e = m.find("levels")) {
    if (!e->node.IsSequence()) r.fail(*e, "expected a list of levels, got " + kindOf(e->node));
    if (e->node.size() < 1 || e->node.size() > static_cast<std::size_t>(core::kMaxAlertLevels))
      r.fail(*e, "expected 1 to " + std::to_string(core::kMaxAlertLevels) + " levels, got " + std::to_string(e->node.size()));
    out.levels = {};
    out.level_count = static_cast<int>(e->node.size());
    for (std::size_t k = 0; k < e->node.size(); ++k) {
      const Value lv{e->node[k], join(e->path, "[" + std::to_string(k) + "]"), lineOf(e->node[k], e->line)};
      const Map lm(r, lv, std::span<const char* const>(kLevelKeys));
      core::AlertLevelSpec& level = out.levels[k];
      level.volume = readVolume(r, lm, true);
      level.alerting_time_s = r.positive(lm.require("alerting_time_s"));
      const Value* early = lm.find("early_alerting_time_s");
      level.early_alerting_time_s = early ? r.positive(*early) : level.alerting_time_s;
      if (early) r.check(level.early_alerting_time_s >= level.alerting_time_s, *early,
                         "must be >= alerting_time_s = " + num(level.alerting_time_s) + ", got " + num(level.early_alerting_time_s));
    }
  }
  try {
    out.validate();
  } catch (const std::invalid_argument& ex) {
    r.fail(v, ex.what());
  }
}

}  // namespace yaml

namespace line {

namespace {
// The JSON object as YAML, read by `read`; a ScenarioError becomes the line's error, naming the field's path.
template <class Read>
void viaYaml(const json& j, const std::string& field, Read&& read) {
  if (!j.is_object()) throw LineError{field, "expected an object, got " + typeOf(j)};
  try {
    const YAML::Node node = YAML::Load(j.dump());
    read(yaml::Reader("<line>"), yaml::Value{node, field, 1});
  } catch (const ScenarioError& e) {
    throw LineError{e.key(), e.message()};
  }
}
}  // namespace

void readWellClear(const json& j, const std::string& field, core::WellClearVolume& volume, core::WellClearVolume& nmac) {
  viaYaml(j, field, [&](const yaml::Reader& r, const yaml::Value& v) { yaml::readWellClear(r, v, volume, nmac); });
}

void readAlerting(const json& j, const std::string& field, core::AlertingParams& out) {
  viaYaml(j, field, [&](const yaml::Reader& r, const yaml::Value& v) { yaml::readAlerting(r, v, out); });
}

}  // namespace line

ojson wellClearJson(const core::WellClearVolume& w) {
  ojson j;
  j["volume"] = std::string(core::toString(w.kind));
  switch (w.kind) {
    case core::VolumeKind::kSphere: j["radius_m"] = number(w.radius_m); break;
    case core::VolumeKind::kCylinder:
      j["dthr_m"] = number(w.dthr_m);
      j["zthr_m"] = number(w.zthr_m);
      break;
    case core::VolumeKind::kDo365:
      j["dmod_m"] = number(w.dmod_m);
      j["hmd_m"] = number(w.hmd_m);
      j["zthr_m"] = number(w.zthr_m);
      j["tthr_s"] = number(w.tthr_s);
      j["tcoa_s"] = number(w.tcoa_s);
      break;
  }
  return j;
}

// The alert monitor's parameters (core/alerting.hpp), for the record and for export-daa --conf.
nlohmann::ordered_json alertingJson(const core::AlertingParams& a) {
  ojson j;
  j["lookahead_s"] = std::isfinite(a.lookahead_s) ? number(a.lookahead_s) : ojson(nullptr);
  j["hysteresis_s"] = number(a.hysteresis_s);
  j["persistence_s"] = number(a.persistence_s);
  j["alerting_m"] = a.m;
  j["alerting_n"] = a.n;
  ojson levels = ojson::array();
  for (int k = 0; k < a.level_count; ++k) {
    const core::AlertLevelSpec& l = a.levels[static_cast<std::size_t>(k)];
    ojson level = wellClearJson(l.volume);
    level["alerting_time_s"] = number(l.alerting_time_s);
    level["early_alerting_time_s"] = number(l.early_alerting_time_s);
    levels.push_back(level);
  }
  j["levels"] = levels;
  return j;
}

namespace {
// A volume's `volume:` and thresholds as YAML lines at `indent` (the first after `first`), doubles shortest
// round-trip; a sphere's radius only when `sphere_radius` (the well_clear sphere's is r_safe).
std::string volumeYaml(const core::WellClearVolume& w, const std::string& first, const std::string& indent, bool sphere_radius) {
  std::string y = first + "volume: " + std::string(core::toString(w.kind)) + "\n";
  auto add = [&](const char* key, double value) { y.append(indent).append(key).append(": ").append(detail::num(value)).append("\n"); };
  switch (w.kind) {
    case core::VolumeKind::kSphere:
      if (sphere_radius) add("radius_m", w.radius_m);
      break;
    case core::VolumeKind::kCylinder:
      add("dthr_m", w.dthr_m);
      add("zthr_m", w.zthr_m);
      break;
    case core::VolumeKind::kDo365:
      add("dmod_m", w.dmod_m);
      add("hmd_m", w.hmd_m);
      add("zthr_m", w.zthr_m);
      add("tthr_s", w.tthr_s);
      add("tcoa_s", w.tcoa_s);
      break;
  }
  return y;
}
}  // namespace

std::string wellClearYaml(const core::WellClearVolume& w, const core::WellClearVolume& nmac) {
  const bool default_nmac = nmac == core::WellClearVolume::nmac();
  if (w.kind == core::VolumeKind::kSphere && default_nmac) return {};
  std::string y = "well_clear:\n" + volumeYaml(w, "  ", "  ", false);
  if (!default_nmac) y += "  nmac: {dthr_m: " + detail::num(nmac.dthr_m) + ", zthr_m: " + detail::num(nmac.zthr_m) + "}\n";
  return y;
}

std::string alertingYaml(const core::AlertingParams& a) {
  if (a == core::AlertingParams::do365b()) return {};
  const auto num = [](double x) { return detail::num(x); };
  std::string y = "alerting:\n";
  y += "  lookahead_s: " + (std::isfinite(a.lookahead_s) ? num(a.lookahead_s) : std::string("0")) + "\n";
  y += "  hysteresis_s: " + num(a.hysteresis_s) + "\n";
  y += "  persistence_s: " + num(a.persistence_s) + "\n";
  y += "  m: " + std::to_string(a.m) + "\n";
  y += "  n: " + std::to_string(a.n) + "\n";
  y += "  levels:\n";
  for (int k = 0; k < a.level_count; ++k) {
    const core::AlertLevelSpec& l = a.levels[static_cast<std::size_t>(k)];
    y += volumeYaml(l.volume, "    - ", "      ", true);
    y += "      alerting_time_s: " + num(l.alerting_time_s) + "\n";
    y += "      early_alerting_time_s: " + num(l.early_alerting_time_s) + "\n";
  }
  return y;
}

}  // namespace deconflict::io
