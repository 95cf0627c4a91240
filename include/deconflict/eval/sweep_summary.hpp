#pragma once
/// @file sweep_summary.hpp
/// The statistics of a sweep (docs/safety.md), computed once from its records: per strategy the rates with their
/// Wilson intervals, the percentiles, the groups by intruder count and motion, the manoeuvre costs, the worst
/// encounters and, when `none` was flown beside it, the paired comparison with `none` (induced and resolved losses,
/// the risk ratio). summary.json and summary.md (io) and the sweep's page (report) render this struct and compute
/// nothing, so they agree by construction. A pure function of the records in (index, strategy) order.

#include <deconflict/core/strategy_io.hpp>
#include <deconflict/encounters/generator.hpp>
#include <deconflict/eval/statistics.hpp>
#include <deconflict/eval/sweep.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::eval {

/// k of n with its 95 % Wilson interval; `rate` is empty when n = 0.
struct Rate {
  std::uint64_t count = 0;
  std::uint64_t n = 0;
  std::optional<double> rate;
  Interval wilson95;
};
Rate rateOf(std::uint64_t k, std::uint64_t n) noexcept;

/// The percentiles summary.json lists, in its order (min, p01, ..., p99, max).
inline constexpr std::array<double, 8> kSummaryPercentiles{0.01, 0.05, 0.10, 0.25, 0.50, 0.75, 0.90, 0.99};
struct Percentiles {
  bool empty = true;
  double min = 0.0, max = 0.0;
  std::array<double, kSummaryPercentiles.size()> at{};  ///< at kSummaryPercentiles
};
/// Of any values (sorted here).
Percentiles percentilesOf(std::vector<double> values);

/// Mean, 95th percentile and maximum; p95 and max are empty for no values (the mean is then 0).
struct CostStats {
  double mean = 0.0;
  std::optional<double> p95, max;
};
CostStats costStatsOf(const std::vector<double>& values);

/// The encounters of one intruder count.
struct GroupStats {
  std::uint64_t encounters = 0;
  Rate loss_of_separation, near_collision;
  std::optional<double> d_min_over_r_safe_p50;
};

/// Per intruder of one motion kind: loss of separation against that intruder.
struct MotionStats {
  std::uint64_t intruders = 0;
  Rate loss_of_separation;
};

struct WorstEncounter {
  std::uint64_t index = 0;
  double d_min_over_r_safe = 0.0, d_min_m = 0.0, r_safe_m = 0.0, t_d_min_s = 0.0;
  std::vector<encounters::MotionType> intruders;
  core::ReportedPhase phase_at_d_min = core::ReportedPhase::kNominal;
  int infeasible_samples = 0;
};
/// How many worst encounters are kept per strategy (deepest intrusion d_min / r_safe first, then by index).
inline constexpr std::size_t kWorstEncounters = 20;

/// The risk ratio of two losses on the same encounters, flown by a strategy and by `none`:
/// RR = (both + induced) / (both + resolved), with the log-normal interval of a ratio of paired proportions (delta
/// method; Var ln RR = (induced + resolved) / ((both + induced)(both + resolved))). Empty value and interval when
/// `none` lost none of the encounters. When the strategy lost none (RR = 0, ln RR undefined) the interval is
/// [0, upper] with the upper bound of the same interval for half a loss (Haldane-Anscombe correction).
struct PairedRiskRatio {
  std::optional<double> value;
  std::optional<Interval> ci95;
};
PairedRiskRatio pairedRiskRatio(std::uint64_t both, std::uint64_t induced, std::uint64_t resolved,
                                double z = kZ95) noexcept;
/// The interval method, as summary.json states it.
inline constexpr std::string_view kPairedRiskRatioMethod =
    "log-normal interval of a ratio of paired proportions: RR = (both + induced) / (both + resolved), "
    "Var(ln RR) = (induced + resolved) / ((both + induced) (both + resolved)); when the strategy lost none, "
    "[0, the upper bound with half a loss]";

/// One strategy against `none` on the same encounters (paired by index).
struct VersusNone {
  std::uint64_t encounters = 0;
  std::uint64_t both_lost = 0;  ///< a loss with the strategy and with `none`
  Rate induced;                 ///< a loss with the strategy where `none` kept separation
  Rate resolved;                ///< a loss with `none` where the strategy kept separation
  Rate closer;                  ///< d_min below none's (whether or not either lost separation)
  PairedRiskRatio risk_ratio;
};

/// The comparison from its counts over `encounters` (rates, Wilson intervals, the paired risk ratio).
VersusNone versusNoneOf(std::uint64_t encounters, std::uint64_t both_lost, std::uint64_t induced,
                        std::uint64_t resolved, std::uint64_t closer) noexcept;

struct ManoeuvreCost {
  CostStats path_deviation_m, plan_offset_m, time_off_plan_s, extra_distance_m, turn_effort_deg, elevation_effort_deg_s;
  std::uint64_t alerted_encounters = 0;
  std::optional<double> first_alert_s_mean;
};

/// Equipage::kAll: the pairs of equipped aircraft over the encounters (every pair of each encounter).
struct EquippedPairStats {
  std::uint64_t pairs = 0;
  Rate losses;                ///< losing pairs of the pairs
  Rate near_collisions;       ///< pairs below the near-collision fraction of r_safe, of the pairs
  Rate encounters_with_loss;  ///< encounters with a losing pair, of the encounters
};

/// SweepSpec::with_own: the ownship's losses with it alone equipped against those with every aircraft equipped, on
/// the same encounters, paired by index.
struct OwnAgainstAll {
  Rate own_loss_of_separation, own_near_collision;
  std::uint64_t lost_by_both = 0, lost_only_all = 0, lost_only_own = 0;
};

struct StrategySummary {
  std::string strategy;
  std::string provenance = "unknown";  ///< strategies::toString of its provenance; "unknown" with no record
  std::uint64_t encounters = 0;
  Rate loss_of_separation, near_collision;
  std::optional<RiskRatio> risk_ratio_vs_none;  ///< unpaired, Katz; when `none` was flown and lost at least once
  Percentiles d_min_m, d_min_over_r_safe;
  std::array<GroupStats, encounters::kMaxIntruders + 1> by_intruder_count{};  ///< [c]: c intruders; 0 unused
  std::array<MotionStats, encounters::kMotionTypeCount> by_intruder_motion{};
  std::array<std::uint64_t, core::kReportedPhaseCount> losses_by_phase_at_d_min{};
  std::uint64_t losses_with_infeasible_samples = 0;
  ManoeuvreCost manoeuvre_cost;
  Rate manoeuvred;  ///< encounters with any decision off the nominal phase (time off plan > 0)
  CostStats manoeuvred_path_deviation_m, manoeuvred_plan_offset_m;
  std::vector<WorstEncounter> worst;
  std::optional<VersusNone> versus_none;  ///< when `none` was flown in the same sweep
  std::optional<EquippedPairStats> equipped_pairs;  ///< Equipage::kAll
  std::optional<OwnAgainstAll> own_against_all;     ///< SweepSpec::with_own
};

struct SweepSummary {
  std::uint64_t encounters_done = 0;
  bool complete = false;
  std::optional<std::size_t> none_index;  ///< `none`'s position in the strategy list, when flown
  std::vector<StrategySummary> per_strategy;
};

/// The summary of the records (every record of encounters 0 .. done - 1, in (index, strategy) order, as runSweep
/// and the sweep's directory hold them). Throws PreconditionError when the records are not whole encounters.
SweepSummary summarizeSweep(const SweepSpec& spec, const std::vector<SweepRecord>& records);

/// Whether a record is a near collision: d_min < fraction * r_safe with the sphere; with a cylinder or do365, the
/// NMAC cylinder entered (sim::Scenario::nmac).
inline bool nearCollision(const SweepRecord& r, double fraction) noexcept {
  if (r.outcome.volume != core::VolumeKind::kSphere) return r.outcome.nmac;
  return r.outcome.d_min_m < fraction * r.r_safe_m;
}

/// The strategies a new sweep flies for a requested list: the list, with `none` appended when it is not in it (the
/// reference of the induced-loss statistics; it costs little). docs/safety.md, "Induced losses".
std::vector<std::string> withReference(std::vector<std::string> strategies);

}  // namespace deconflict::eval
