#pragma once
/// @file generator.hpp
/// Random encounters for Monte Carlo safety evaluation (docs/encounters.md). The sweep that flies them is
/// eval/sweep.hpp.
///
/// Every encounter is built backwards from chosen closest approaches on the ownship's planned path: for each
/// intruder a time t_ca, a horizontal and a vertical miss, a speed, an encounter angle and a climb are drawn,
/// the intruder is put at the planned ownship position at t_ca plus the miss vector (orthogonal to the relative
/// velocity there), and its true motion is run back to t = 0. With the default model every intruder is therefore a
/// real conflict (the miss is below r_safe), with a stationary range at t_ca; a model whose misses lie above
/// r_safe and whose plan clearance keeps every true path away from the plan (scenarios/encounters/near-miss.yaml)
/// has no real conflict at all, and measures nuisance manoeuvres.
///
/// Randomness: one counter-based stream per (seed, index) (SplitMix64 over a counter, portable, no library
/// distribution), so any encounter is rebuilt from (seed, index) alone, on any machine and in any order.
///
/// The model also carries what the ownship's strategy sees (sensing), the wind everyone flies in and the fixed-wing
/// limits (bank and elevation lags included); every generated scenario takes them as they are. Encounters are
/// placed in the air mass: with wind, intruders and an ownship that flies its plan's angles drift together, and
/// their geometry is the still-air one (docs/encounters.md, "Wind and sensing").
///
/// Simplifications: intruders do not react; the ownship starts at the origin in wings-level flight on its plan;
/// the fixed-wing model has the ideal response (T_phi = T_theta = 0) unless the model file says otherwise.

#include <deconflict/sim/random.hpp>
#include <deconflict/sim/scenario.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::encounters {

/// The intruder's unknown motion.
enum class MotionType {
  kNone,                  ///< constant velocity
  kConstantAcceleration,  ///< constant acceleration along its (straight) velocity
  kPaper,                 ///< the paper's a0 cos(2 pi t / period), period 120 s by default (cos(pi t / 60))
  kConstantTurn,          ///< constant turn rate (a helix)
  kRandomJerk,            ///< piecewise-linear random acceleration (piecewise-constant jerk)
};
inline constexpr std::size_t kMotionTypeCount = 5;
inline constexpr std::size_t kMaxIntruders = 8;
std::string_view toString(MotionType m) noexcept;
/// Parses "none", "constant_acceleration", "paper", "constant_turn", "random_jerk"; false if unknown.
bool parseMotionType(std::string_view s, MotionType& out) noexcept;

/// A uniform distribution on [lo, hi] (lo == hi: a constant).
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

/// The distributions encounters are drawn from, SI. Loaded from YAML by io::loadEncounterModel.
struct EncounterModel {
  std::string name = "default";
  double duration_s = 100.0;
  double t_sam_s = 1.0;
  Range r_safe_m{300.0, 600.0};
  Range c_r{0.0, 0.05};
  double r_collision_fraction = 0.1;  ///< near collision: d_min < this * r_safe
  /// Every encounter's avoidance.lookahead_s (`lookahead_s:`): strategies manoeuvre only for conflicts within it;
  /// 0 unlimited (the paper's ES).
  double lookahead_s = 0.0;

  Range own_speed_mps{40.0, 60.0};
  double own_turn_probability = 0.5;                  ///< planned path is a helix with this probability
  Range own_turn_rate_rad_s{degToRad(1.0), degToRad(3.0)};  ///< magnitude; the sign is a fair coin
  double own_climb_probability = 0.3;                 ///< planned path climbs or descends with this probability
  Range own_climb_rad{degToRad(-5.0), degToRad(5.0)};

  std::vector<double> intruder_count_weights{0.6, 0.3, 0.1};  ///< P(1 intruder), P(2), ... (normalised)
  Range t_ca_s{30.0, 70.0};
  Range horizontal_miss_fraction{0.0, 0.9};  ///< |horizontal miss| / r_safe; the side is a fair coin
  Range vertical_miss_fraction{-0.3, 0.3};   ///< vertical miss / r_safe
  double miss_min_fraction = 0.0;            ///< |miss vector| / r_safe is at least this (redrawn otherwise)
  double miss_max_fraction = 0.95;           ///< |miss vector| / r_safe stays below this (redrawn otherwise)
  /// With > 0, an intruder whose true path comes within this * r_safe of the ownship's plan at any time of the
  /// run (checked every t_sam / 10) is redrawn: no real conflict, whatever the motion does away from t_ca.
  double plan_clearance_min_fraction = 0.0;
  Range intruder_speed_mps{30.0, 80.0};
  Range encounter_angle_rad{-kPi, kPi};      ///< intruder heading minus ownship heading at t_ca
  Range intruder_climb_rad{degToRad(-10.0), degToRad(10.0)};
  double min_initial_range_factor = 1.5;     ///< every intruder starts beyond this * A_t (redrawn otherwise)

  std::array<double, kMotionTypeCount> motion_weights{0.2, 0.2, 0.2, 0.2, 0.2};  ///< by MotionType
  Range along_acceleration_mps2{-0.4, 0.4};  ///< constant_acceleration
  Range paper_amplitude_mps2{0.5, 2.5};      ///< paper: |a0|, horizontal direction uniform
  double paper_vertical_fraction = 0.25;     ///< paper: a0_z = this * |a0| * uniform(-1, 1)
  double paper_period_s = 120.0;
  Range turn_rate_rad_s{degToRad(1.0), degToRad(6.0)};  ///< constant_turn: magnitude; the sign is a fair coin
  double jerk_knot_interval_s = 10.0;        ///< random_jerk: knot spacing
  double jerk_acceleration_max_mps2 = 2.0;   ///< random_jerk: knots uniform in the horizontal disc of this radius
  double jerk_vertical_fraction = 0.25;      ///< random_jerk: knot a_z = this * max * uniform(-1, 1)
  Range intruder_speed_limits_mps{20.0, 150.0};  ///< accelerating intruders stay inside over the run (redrawn)

  model::FixedWingLimits limits;  ///< the ownship's model, lags included (`limits:`)
  sim::Sensing sensing;           ///< what its strategy sees (`sensing:`; default perfect)
  sim::Wind wind;                 ///< the air mass (`wind:`; default still air)
  /// The volume losses are counted against and the NMAC cylinder (`well_clear:`; sim::Scenario::well_clear), and
  /// the alert monitor's levels (`alerting:`; DO-365B's by default).
  core::WellClearVolume well_clear;
  core::WellClearVolume nmac = core::WellClearVolume::nmac();
  core::AlertingParams alerting = core::AlertingParams::do365b();
  /// Every encounter's strategy parameters (`strategy_params:`, as a scenario's; empty: each strategy's defaults).
  /// A sweep's `--strategy-param` goes over them (eval::SweepSpec::strategy_params).
  sim::StrategyParams strategy_params;

  /// Throws PreconditionError naming the field, its value and the rule.
  void validate() const;
};

/// What was drawn for one intruder (SI), for the records and the breakdowns.
struct IntruderDraw {
  MotionType motion = MotionType::kNone;
  double t_ca_s = 0.0;
  double horizontal_miss_m = 0.0;   ///< signed: > 0 on the ownship's left at t_ca
  double vertical_miss_m = 0.0;     ///< > 0 above
  double miss_m = 0.0;              ///< |miss vector| at t_ca
  double speed_mps = 0.0;           ///< at t_ca
  double encounter_angle_rad = 0.0;
  double climb_rad = 0.0;
  double motion_parameter = 0.0;    ///< along acceleration, |a0|, turn rate, or jerk max; 0 for none
};

struct Encounter {
  std::uint64_t seed = 0;
  std::uint64_t index = 0;
  sim::Scenario scenario;           ///< named "enc-<seed>-<index>", with seed = the encounter's stream key
  std::vector<IntruderDraw> draws;  ///< one per intruder, in scenario order
};

/// Builds encounter `index` of the stream `seed`. Pure: the same arguments give the same encounter bitwise.
/// Throws PreconditionError on an invalid model.
Encounter generateEncounter(const EncounterModel& model, std::uint64_t seed, std::uint64_t index);

/// The counter-based generator encounters are drawn from (sim/random.hpp): one stream per (seed, index).
using sim::CounterRng;


}  // namespace deconflict::encounters
