#pragma once
/// @file alert_observer.hpp
/// The alert monitor of a flight: DAIDALUS-shaped alert levels (core/alerting.hpp) computed at every decision from
/// what the ownship's strategy saw (its navigation estimate and the intruder reports; the truth with perfect
/// sensing), whatever the strategy, `none` included. It observes; it never steers.

#include <deconflict/core/alerting.hpp>
#include <deconflict/sim/engine.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace deconflict::sim {

class AlertObserver final : public Observer {
 public:
  /// Buffers sized once for `intruders`. Throws PreconditionError on invalid parameters.
  AlertObserver(const core::AlertingParams& params, std::size_t intruders);
  void onDecision(const DecisionView& d) override;

  /// The output level in force: overall, and of intruder i (scenario order; 0 when not shown at the last decision
  /// or filtered out). An aircraft not shown is not traffic then, as in DAIDALUS: its M-of-N window waits, and
  /// starts afresh when it is first shown or shown again after more than hysteresis_s.
  int level() const noexcept { return overall_; }
  int intruderLevel(std::size_t i) const noexcept { return raw_[i] == kNotShown ? 0 : filters_[i].level(); }
  /// The first decision time at or above level 1, 2, 3 (index level - 1); -1: never reached.
  const std::array<double, core::kMaxAlertLevels>& firstAtLevel() const noexcept { return first_; }

 private:
  core::AlertingParams params_;
  std::vector<core::AlertFilter> filters_;
  std::vector<int> in_force_;   // per report of the decision: its intruder's level in force
  std::vector<int> raw_shown_;  // per report of the decision
  static constexpr int kNotShown = -1;
  std::vector<int> raw_;        // per intruder; kNotShown when not shown at the last decision
  int overall_ = 0;
  std::array<double, core::kMaxAlertLevels> first_{-1.0, -1.0, -1.0};
};

}  // namespace deconflict::sim
