#pragma once
// Private helpers shared by the strategies: parameter overrides with validation, input checks, and the
// conversion of a desired velocity into the heading / elevation / speed the model flies.
#include <deconflict/core/geometry.hpp>
#include <deconflict/core/right_of_way.hpp>
#include <deconflict/strategies/baselines.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::strategies::detail {

/// Reads `strategy_params.<strategy>` overrides. Every key must be one of those declared with a read; finish()
/// throws std::invalid_argument naming an unknown key and the known ones.
class ParamReader {
 public:
  ParamReader(const StrategyContext& context, std::string_view strategy);
  /// Replaces `value` (the default) by the override of `key`, if any, and checks the rule of the name; each throws
  /// std::invalid_argument naming strategy, key, value and the rule (non-finite overrides and a flag given for a
  /// number included).
  void readPositive(std::string_view key, double& value);
  void readNonNegative(std::string_view key, double& value);
  void readOpenUnit(std::string_view key, double& value);       // in (0, 1)
  void readUnitInterval(std::string_view key, double& value);   // in (0, 1]
  void readFlag(std::string_view key, bool& value);             // true / false, or 1 / 0
  void readWholeNonNegative(std::string_view key, int& value);  // 0, 1, 2, ...
  void readWholePositive(std::string_view key, int& value);     // 1, 2, 3, ...
  void readRightOfWay(std::string_view key, core::RightOfWay& value);  // none, rules-of-the-air, id
  /// Throws std::invalid_argument for an override whose key none of the reads named, listing the known ones.
  void finish() const;

 private:
  /// The override of `key`, or null; remembers the key as known.
  const sim::ParameterValue* find(std::string_view key);
  /// The override of `key` as a number (a flag throws), or nullopt.
  std::optional<double> number(std::string_view key);
  void read(std::string_view key, double& value, bool ok(double), std::string_view rule);
  void readWhole(std::string_view key, int& value, double min, std::string_view rule);
  [[noreturn]] void fail(std::string_view key, const std::string& value, std::string_view rule) const;
  const std::map<std::string, sim::ParameterValue>* overrides_ = nullptr;
  std::string strategy_;
  std::vector<std::string> known_;
};

/// Throws PreconditionError on non-finite input or more intruders than the buffers hold.
void checkInput(const char* function, const core::StrategyInput& input, std::size_t max_intruders);

/// Heading, elevation and speed of a desired velocity. A (near) zero velocity keeps the current direction.
core::StrategyOutput outputFromVelocity(const Vec3& desired_mps, const Vec3& current_mps, double speed_mps);

/// The plan with a pull back to it, from the input's position. Speed-changing strategies (`speed_limits` given) fly
/// the magnitude of the pull-back velocity within the limits, so they also catch up along the track; the others
/// keep their (air)speed.
core::StrategyOutput followPlan(const core::PlannedPath& plan, double t_s, double t_sam_s,
                                const core::StrategyInput& input, double gain_1_s,
                                const model::FixedWingLimits* speed_limits);

/// avoidance.lookahead_s (0: unlimited): a conflict whose closest approach is more than this ahead is left alone.
/// True when the intruder at `r_m` (from the ownship) with relative velocity `v_rel_mps` (intruder less ownship) is
/// within it: unlimited, not closing, or closest approach within lookahead_s (core::assessIntruder's rule, which
/// bounds ES). No allocation.
inline bool withinLookahead(const Vec3& r_m, const Vec3& v_rel_mps, double lookahead_s) noexcept {
  if (!(lookahead_s > 0.0)) return true;
  const core::ClosestApproach c = core::closestApproach(r_m, v_rel_mps);
  return c.approach != core::Approach::kClosing || c.tau_s <= lookahead_s;
}

/// A strategy's own conflict horizon bounded by avoidance.lookahead_s (0: unlimited, the horizon as it is).
inline double boundedHorizon(double horizon_s, double lookahead_s) noexcept {
  return lookahead_s > 0.0 ? std::min(horizon_s, lookahead_s) : horizon_s;
}

/// A speed inside the model's limits.
inline double clampSpeed(double speed_mps, const model::FixedWingLimits& limits) noexcept {
  return std::min(std::max(speed_mps, limits.speed_min_mps), limits.speed_max_mps);
}

/// Horizontal unit normal to the left of a heading, (-sin gamma, cos gamma, 0).
inline Vec3 leftOf(double heading_rad) noexcept { return {-std::sin(heading_rad), std::cos(heading_rad), 0.0}; }

/// Relative speeds below this (m/s) are treated as no relative motion: 1e-9 m/s moves a millimetre in 11 days,
/// far below anything that matters, far above round-off of speeds of order 100 m/s (1e-14).
inline constexpr double kTinySpeed = 1e-9;
/// Distances below this (m) are treated as coincident positions, for the same reason.
inline constexpr double kTinyDistance = 1e-9;

}  // namespace deconflict::strategies::detail
