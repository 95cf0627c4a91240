#pragma once
/// @file strategies.hpp
/// The strategies behind core::Strategy: `es` (the paper's strategy, core::Guidance) and `none` (fly the
/// plan). Baselines join here.

#include <deconflict/engine.hpp>
#include <deconflict/model.hpp>
#include <deconflict/strategy.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <memory>
#include <string_view>
#include <vector>

namespace deconflict::strategies {

/// What a strategy is built from: the ownship's plan, ES parameters (r_safe, c_r, t_sam, ...), the model limits
/// and how many intruders it will see at most (buffers are sized once).
struct StrategyContext {
  core::PlannedPath plan;
  core::GuidanceParams guidance;
  model::FixedWingLimits limits;
  std::size_t max_intruders = 0;
  /// Per-strategy overrides of parameter defaults: strategy name -> key -> SI value. An unknown key throws
  /// std::invalid_argument naming it.
  std::map<std::string, std::map<std::string, double>> strategy_params;
  /// For `clairvoyant` only (a bound, not deployable; no real strategy may read these): every intruder's true
  /// motion in scenario order, and the length of the run it is scored over (0: unknown).
  std::vector<sim::IntruderSpec> intruder_truth;
  double horizon_s = 0.0;
};

/// Names accepted by makeStrategy, in display order.
std::vector<std::string_view> strategyNames();

/// Builds a strategy by name. Throws std::invalid_argument naming the unknown name and the known ones.
std::unique_ptr<core::Strategy> makeStrategy(std::string_view name, const StrategyContext& context);

/// ES: core::Guidance behind the strategy interface; speed kept.
class EsStrategy final : public core::Strategy {
 public:
  explicit EsStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "es"; }
  core::Provenance provenance() const noexcept override { return core::Provenance::kPublished; }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return guidance_.plannedAt(t_s); }
  const core::Guidance& guidance() const noexcept { return guidance_; }
  const core::GuidanceOutput& last() const noexcept { return last_; }

 private:
  core::Guidance guidance_;
  core::GuidanceOutput last_;
};

/// `none`: flies the plan and ignores every intruder.
class PlanFollower final : public core::Strategy {
 public:
  explicit PlanFollower(const StrategyContext& context) : plan_(context.plan), t_sam_s_(context.guidance.t_sam_s) {}
  std::string_view name() const noexcept override { return "none"; }
  core::Provenance provenance() const noexcept override { return core::Provenance::kPublished; }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s); }

 private:
  core::PlannedPath plan_;
  double t_sam_s_;
};

}  // namespace deconflict::strategies
