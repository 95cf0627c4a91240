#include "baseline_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <variant>

namespace deconflict::strategies {

namespace detail {

namespace {
// A count or a number as a double; flags are refused by the callers first.
double numeric(const sim::ParameterValue& v) {
  return std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v);
}
}  // namespace

ParamReader::ParamReader(const StrategyContext& context, std::string_view strategy) : strategy_(strategy) {
  const auto it = context.strategy_params.find(strategy_);
  if (it != context.strategy_params.end()) overrides_ = &it->second;
}

const sim::ParameterValue* ParamReader::find(std::string_view key) {
  known_.emplace_back(key);
  if (overrides_ == nullptr) return nullptr;
  const auto it = overrides_->find(std::string(key));
  return it == overrides_->end() ? nullptr : &it->second;
}

std::optional<double> ParamReader::number(std::string_view key) {
  const sim::ParameterValue* v = find(key);
  if (v == nullptr) return std::nullopt;
  if (const bool* flag = std::get_if<bool>(v)) fail(key, *flag ? "true" : "false", "must be a number");
  if (const std::string* word = std::get_if<std::string>(v)) fail(key, *word, "must be a number");
  const double x = numeric(*v);
  if (!std::isfinite(x)) fail(key, deconflict::detail::str(x), "must be finite");
  return x;
}

void ParamReader::read(std::string_view key, double& value, bool ok(double), std::string_view rule) {
  if (const auto x = number(key)) value = *x;
  if (!ok(value)) fail(key, deconflict::detail::str(value), rule);
}

void ParamReader::readWhole(std::string_view key, int& value, double min, std::string_view rule) {
  const auto x = number(key);
  if (!x) return;
  const double largest = std::numeric_limits<int>::max();  // a count no strategy could use beyond
  if (!(*x >= min && *x == std::floor(*x) && *x <= largest)) fail(key, deconflict::detail::str(*x), rule);
  value = static_cast<int>(*x);
}

void ParamReader::fail(std::string_view key, const std::string& value, std::string_view rule) const {
  throw std::invalid_argument("strategy_params." + strategy_ + "." + std::string(key) + " = " + value + " " +
                              std::string(rule));
}

void ParamReader::readPositive(std::string_view key, double& value) {
  read(key, value, [](double v) { return v > 0.0; }, "must be > 0");
}
void ParamReader::readNonNegative(std::string_view key, double& value) {
  read(key, value, [](double v) { return v >= 0.0; }, "must be >= 0");
}
void ParamReader::readOpenUnit(std::string_view key, double& value) {
  read(key, value, [](double v) { return v > 0.0 && v < 1.0; }, "must be in (0, 1)");
}
void ParamReader::readUnitInterval(std::string_view key, double& value) {
  read(key, value, [](double v) { return v > 0.0 && v <= 1.0; }, "must be in (0, 1]");
}
void ParamReader::readFlag(std::string_view key, bool& value) {
  const sim::ParameterValue* v = find(key);
  if (v == nullptr) return;
  if (const bool* flag = std::get_if<bool>(v)) {
    value = *flag;
    return;
  }
  if (const std::string* word = std::get_if<std::string>(v)) fail(key, *word, "must be true or false (or 1 or 0)");
  // 1 / 0 as numbers too: scenario files written before flags were typed say so.
  const double x = numeric(*v);
  if (x != 0.0 && x != 1.0) fail(key, deconflict::detail::str(x), "must be true or false (or 1 or 0)");
  value = x == 1.0;
}
void ParamReader::readWholeNonNegative(std::string_view key, int& value) {
  readWhole(key, value, 0.0, "must be a whole number >= 0");
}
void ParamReader::readWholePositive(std::string_view key, int& value) {
  readWhole(key, value, 1.0, "must be a whole number >= 1");
}

void ParamReader::readRightOfWay(std::string_view key, core::RightOfWay& value) {
  const sim::ParameterValue* v = find(key);
  if (v == nullptr) return;
  const std::string* word = std::get_if<std::string>(v);
  const auto rule = word ? core::parseRightOfWay(*word) : std::nullopt;
  if (!rule) {
    const std::string given = word ? *word : std::holds_alternative<bool>(*v) ? (std::get<bool>(*v) ? "true" : "false")
                                                                             : deconflict::detail::str(numeric(*v));
    fail(key, given, "must be none, rules-of-the-air or id");
  }
  value = *rule;
}

void ParamReader::finish() const {
  if (overrides_ == nullptr) return;
  for (const auto& [key, value] : *overrides_) {
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string list;
    for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
    throw std::invalid_argument("strategy_params." + strategy_ + ": unknown parameter '" + key + "' (known: " + list +
                                ")");
  }
}

core::WellClearVolume strategyVolume(const StrategyContext& context, double factor) {
  if (context.well_clear.kind == core::VolumeKind::kSphere) return context.well_clear;
  const core::WellClearVolume v = context.well_clear.scaled(factor);
  v.validate();
  return v;
}

SurrogateMap surrogateAgainst(const core::WellClearVolume& volume, const Vec3& intruder_mps,
                              double own_speed_max_mps) noexcept {
  SurrogateMap m;
  if (volume.kind == core::VolumeKind::kSphere) {
    m.radius_m = m.horizontal_m = m.vertical_m = volume.radius_m;
    return m;
  }
  double d = volume.dthr_m, z = volume.zthr_m;
  if (volume.kind == core::VolumeKind::kDo365) {
    const double v_h = std::hypot(intruder_mps.x(), intruder_mps.y()) + own_speed_max_mps;
    const double v_z = std::abs(intruder_mps.z()) + own_speed_max_mps;
    const double stretch = volume.tthr_s * v_h;
    d = 0.5 * (stretch + std::sqrt(stretch * stretch + 4.0 * volume.dmod_m * volume.dmod_m));
    z = std::max(volume.zthr_m, v_z * volume.tcoa_s);
  }
  m.horizontal_m = d;
  m.vertical_m = z;
  m.scale = d / z;
  m.radius_m = std::sqrt(2.0) * d;
  return m;
}

void checkInput(const char* function, const core::StrategyInput& input, std::size_t max_intruders) {
  requireFinite(function, "t_s", input.t_s);
  requireFinite(function, "own.position_m", input.own.position_m);
  requireFinite(function, "own.velocity_mps", input.own.velocity_mps);
  requireFinite(function, "bank_rad", input.bank_rad);
  if (input.intruders.size() > max_intruders) {
    deconflict::detail::throwPrecondition(function, "intruders.size() = " + std::to_string(input.intruders.size()) +
                                                        " exceeds max_intruders = " + std::to_string(max_intruders));
  }
  for (const core::IntruderState& b : input.intruders) {
    requireFinite(function, "intruder.position_m", b.position_m);
    requireFinite(function, "intruder.velocity_mps", b.velocity_mps);
  }
}

core::StrategyOutput outputFromVelocity(const Vec3& desired_mps, const Vec3& current_mps, double speed_mps) {
  core::StrategyOutput out;
  const Vec3& v = desired_mps.norm() > kTinySpeed ? desired_mps : current_mps;
  out.heading_rad = headingOf(v);
  out.elevation_rad = elevationOf(v);
  out.speed_mps = speed_mps;
  return out;
}

core::StrategyOutput followPlan(const core::PlannedPath& plan, double t_s, double t_sam_s,
                                const core::StrategyInput& input, double gain_1_s,
                                const model::FixedWingLimits* speed_limits) {
  const Vec3 v = plan.returnVelocity(t_s, t_sam_s, input.own.position_m, gain_1_s);
  const Vec3& air = input.airVelocity();
  const double speed = speed_limits != nullptr ? clampSpeed(v.norm(), *speed_limits) : air.norm();
  core::StrategyOutput out = outputFromVelocity(v, air, speed);
  out.plan_time_s = t_s;
  return out;
}

}  // namespace detail
}  // namespace deconflict::strategies
