#pragma once
// Private helpers shared by the strategies: parameter overrides with validation, input checks, and the
// conversion of a desired velocity into the heading / elevation / speed the model flies.
#include <deconflict/core/geometry.hpp>
#include <deconflict/core/right_of_way.hpp>
#include <deconflict/core/well_clear.hpp>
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

/// The chosen well-clear volume as the baselines avoid it (docs/design.md, "The baselines and the well-clear
/// volume"): a static cylinder that holds every state the volume calls violated, then the ellipsoid that holds the
/// cylinder, which the map T = diag(1, 1, s) turns into a sphere. Relative motion is linear, so a baseline runs its
/// sphere geometry on (T r, T v) with the sphere's radius and takes a velocity or acceleration back with T^-1.
///   - sphere: T the identity; each strategy keeps its sphere code and radius as they were (every output keeps its
///     bytes).
///   - cylinder (DTHR, ZTHR): itself.
///   - do365 (DMOD, HMD, ZTHR, TTHR, TCOA): violated at a time needs |s_z| <= max(ZTHR, |v_z| TCOA) and either
///     r <= DMOD or r^2 - DMOD^2 <= TTHR (-s_h . v_h) <= TTHR r |v_h|, so r <= D(V) = (TTHR V + sqrt(TTHR^2 V^2 +
///     4 DMOD^2)) / 2 while |v_h| <= V: the cylinder (D(V_h), max(ZTHR, V_z TCOA)) with V_h and V_z bounds of the
///     relative horizontal and vertical speeds (the intruder's own plus the ownship's largest). HMD only narrows
///     the volume, so it does not enter. (The cylinder of max(DMOD, HMD) alone is not enough: tau_mod calls a state
///     violated from its horizontal closest approach ahead, which may come when the altitudes have parted.)
///   - the ellipsoid: semi-axes sqrt2 (D, D, Z), the smallest of the cylinder's own aspect that holds it (its rim
///     (D, Z) is on it); s = D / Z, and in T-space a sphere of radius sqrt2 D.
/// Every distance of the volume is taken times `factor` (a strategy's radius over r_safe: FFTC's A_t / r_safe).
/// No allocation.
struct SurrogateMap {
  double radius_m = 0.0;      ///< the sphere's radius in T-space
  double scale = 1.0;         ///< s of T = diag(1, 1, s)
  double horizontal_m = 0.0;  ///< the cylinder's radius and half-height (for strategies that use them directly)
  double vertical_m = 0.0;
  Vec3 to(const Vec3& x) const noexcept { return {x.x(), x.y(), scale * x.z()}; }
  Vec3 from(const Vec3& x) const noexcept { return {x.x(), x.y(), x.z() / scale}; }
};
/// The strategy's volume: the chosen one (StrategyContext::well_clear) with its distances times `factor` (a
/// strategy's radius over r_safe), validated. The sphere stays the sphere (its strategies keep their own code).
core::WellClearVolume strategyVolume(const StrategyContext& context, double factor);
/// The map and radius of a cylinder or do365 `volume` (a strategy's, above) against an intruder of velocity
/// `intruder_mps` when the ownship flies at most `own_speed_max_mps` (do365's bounds V_h and V_z; the cylinder's
/// map is the same for every intruder). For the sphere: the identity and its radius.
SurrogateMap surrogateAgainst(const core::WellClearVolume& volume, const Vec3& intruder_mps,
                              double own_speed_max_mps) noexcept;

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
