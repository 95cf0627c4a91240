// The sensing, wind and limits settings as JSON and YAML (include/deconflict/io/world.hpp).
#include <deconflict/io/format.hpp>
#include <deconflict/io/world.hpp>

#include "detail.hpp"
#include "sensing_fields.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

namespace deconflict::io {

namespace {

using ojson = nlohmann::ordered_json;

ojson number(double x) { return roundedJson(x); }

using detail::kSensingFields;
using detail::SensingField;

std::string vec(const Vec3& v) {
  std::string out(1, '[');  // append, not "[" + ...: GCC 12 raises a false -Wrestrict on the latter
  out.append(detail::num(v.x())).append(", ").append(detail::num(v.y())).append(", ").append(detail::num(v.z())).append("]");
  return out;
}

}  // namespace

ojson sensingJson(const sim::Sensing& s) {
  ojson j;
  j["preset"] = sim::sensingPresetName(s);
  for (const SensingField& f : kSensingFields) j[f.key] = number(s.*f.value);
  return j;
}

ojson windJson(const sim::Wind& w) {
  ojson j;
  j["velocity_mps"] = ojson::array({number(w.velocity_mps.x()), number(w.velocity_mps.y()), number(w.velocity_mps.z())});
  j["speed_mps"] = number(w.velocity_mps.norm());
  j["gust_sigma_h_mps"] = number(w.gust_sigma_h_mps);
  j["gust_sigma_v_mps"] = number(w.gust_sigma_v_mps);
  j["gust_correlation_s"] = number(w.gust_correlation_s);
  j["gust_step_s"] = number(w.gust_step_s);
  return j;
}

ojson limitsJson(const model::FixedWingLimits& l) {
  ojson j;
  j["turn_rate_max_deg_s"] = number(radToDeg(l.turn_rate_max_rad_s));
  j["elevation_rate_max_deg_s"] = number(radToDeg(l.elevation_rate_max_rad_s));
  j["bank_max_deg"] = number(radToDeg(l.bank_max_rad));
  j["climb_max_deg"] = number(radToDeg(l.climb_max_rad));
  j["dive_max_deg"] = number(radToDeg(l.dive_max_rad));
  j["speed_min_mps"] = number(l.speed_min_mps);
  j["speed_max_mps"] = number(l.speed_max_mps);
  j["acceleration_max_mps2"] = number(l.acceleration_max_mps2);
  j["t_phi_s"] = number(l.t_phi_s);
  j["t_theta_s"] = number(l.t_theta_s);
  return j;
}

std::string sensingYaml(const sim::Sensing& s) {
  const sim::Sensing defaults;
  std::string y;
  for (const SensingField& f : kSensingFields)
    if (s.*f.value != defaults.*f.value) y.append("  ").append(f.key).append(": ").append(detail::num(s.*f.value)).append("\n");
  return y.empty() ? y : "sensing:\n" + y;
}

std::string windYaml(const sim::Wind& w) {
  const sim::Wind d;
  std::string y;
  auto add = [&y](const char* key, double value) { y.append("  ").append(key).append(": ").append(detail::num(value)).append("\n"); };
  if (w.velocity_mps != d.velocity_mps) y.append("  velocity_mps: ").append(vec(w.velocity_mps)).append("\n");
  if (w.gust_sigma_h_mps != d.gust_sigma_h_mps) add("gust_sigma_h_mps", w.gust_sigma_h_mps);
  if (w.gust_sigma_v_mps != d.gust_sigma_v_mps) add("gust_sigma_v_mps", w.gust_sigma_v_mps);
  if (w.gust_correlation_s != d.gust_correlation_s) add("gust_correlation_s", w.gust_correlation_s);
  if (w.gust_step_s != d.gust_step_s) add("gust_step_s", w.gust_step_s);
  return y.empty() ? y : "wind:\n" + y;
}

std::string limitsYaml(const model::FixedWingLimits& l) {
  const model::FixedWingLimits d;
  std::string y;
  auto add = [&y](const char* key, double value) { y.append("  ").append(key).append(": ").append(detail::num(value)).append("\n"); };
  if (l.turn_rate_max_rad_s != d.turn_rate_max_rad_s) add("turn_rate_max_deg_s", radToDeg(l.turn_rate_max_rad_s));
  if (l.elevation_rate_max_rad_s != d.elevation_rate_max_rad_s)
    add("elevation_rate_max_deg_s", radToDeg(l.elevation_rate_max_rad_s));
  if (l.bank_max_rad != d.bank_max_rad) add("bank_max_deg", radToDeg(l.bank_max_rad));
  if (l.climb_max_rad != d.climb_max_rad) add("climb_max_deg", radToDeg(l.climb_max_rad));
  if (l.dive_max_rad != d.dive_max_rad) add("dive_max_deg", radToDeg(l.dive_max_rad));
  if (l.speed_min_mps != d.speed_min_mps) add("speed_min_mps", l.speed_min_mps);
  if (l.speed_max_mps != d.speed_max_mps) add("speed_max_mps", l.speed_max_mps);
  if (l.acceleration_max_mps2 != d.acceleration_max_mps2) add("acceleration_max_mps2", l.acceleration_max_mps2);
  if (l.t_phi_s != d.t_phi_s) add("t_phi_s", l.t_phi_s);
  if (l.t_theta_s != d.t_theta_s) add("t_theta_s", l.t_theta_s);
  return y.empty() ? y : "limits:\n" + y;
}

sim::Sensing sensingPresetOrThrow(const std::string& name) {
  if (const auto preset = sim::sensingPreset(name)) return *preset;
  std::string known;
  for (std::string_view n : sim::sensingPresetNames()) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown sensing preset '" + name + "' (known: " + known + ")");
}

std::string describeWind(const sim::Wind& w) {
  if (w.calm()) return "none";
  char buf[160];
  if (w.gusty()) {
    std::snprintf(buf, sizeof buf, "%.1f m/s, gusts %.2g/%.2g m/s (h/v), tau %.3g s", w.velocity_mps.norm(),
                  w.gust_sigma_h_mps, w.gust_sigma_v_mps, w.gust_correlation_s);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f m/s, no gusts", w.velocity_mps.norm());
  }
  return buf;
}

}  // namespace deconflict::io
