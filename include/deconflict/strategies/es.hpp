#pragma once
/// @file es.hpp
/// `es`, the paper's strategy (core::Guidance behind the strategy interface), and `none` (fly the plan).

#include <deconflict/core/guidance.hpp>
#include <deconflict/strategies/strategy.hpp>

namespace deconflict::strategies {

/// ES: core::Guidance behind the strategy interface; speed kept.
class EsStrategy final : public Strategy {
 public:
  explicit EsStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "es"; }
  Provenance provenance() const noexcept override { return Provenance::kPublished; }
  /// Empty, or right_of_way when strategy_params.es sets a rule other than none.
  ParameterList parameters() const override;
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return guidance_.plannedAt(t_s); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return guidance_.plannedPositionAt(t_s); }
  /// The last decision in full: ES's success diagnostics (docs/design.md section 4.7) and the most urgent intruder.
  const core::GuidanceOutput& last() const noexcept { return last_; }

 private:
  core::Guidance guidance_;
  core::GuidanceOutput last_;
  core::RightOfWay right_of_way_ = core::RightOfWay::kNone;
};

/// `none`: flies the plan and ignores every intruder.
class PlanFollower final : public Strategy {
 public:
  explicit PlanFollower(const StrategyContext& context) : plan_(context.plan), t_sam_s_(context.guidance.t_sam_s) {}
  std::string_view name() const noexcept override { return "none"; }
  Provenance provenance() const noexcept override { return Provenance::kPublished; }
  ParameterList parameters() const override { return {}; }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s); }
  Vec3 plannedPositionAt(double t_s) const noexcept override { return plan_.positionAt(t_s); }

 private:
  core::PlannedPath plan_;
  double t_sam_s_;
};

}  // namespace deconflict::strategies
