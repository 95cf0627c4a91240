#pragma once
/// @file clairvoyant.hpp
/// `clairvoyant`: a bound to measure real strategies against, NOT deployable. It reads every intruder's true
/// future motion (StrategyContext::intruder_truth), which no sensor provides, and at its first decision flies, in
/// its head, a fixed family of manoeuvres with the same fixed-wing model and limits as everyone else; it then
/// flies the cheapest one that keeps every intruder beyond the alert threshold A_t over the horizon, or, if none
/// does, the one with the largest d_min.
///
/// The family (docs/safety.md): from the first decision, heading = planned heading + dgamma and elevation =
/// planned elevation + dtheta (clipped to the limits; the model's rate limits shape the transitions), held until
/// a return time, then back to the plan by pursuit of the planned position `lookahead_s` ahead.
///   dgamma in {0, +-15, +-30, +-45, +-60, +-90} deg, dtheta in {0, +-10, +-20, +-30} deg,
///   return at t_last + 5 s, t_last + 20 s, or never, with t_last the last nominal closest approach of any
///   intruder (from the true motion). Candidates are tried in order of cost |dgamma| + 1.5 |dtheta| (deg), then
///   return time; the first that clears A_t wins.
///
/// Each candidate's future is flown by the flight engine (engine.hpp) with the same model, limits and integration
/// policy as the sweep, so a sweep flight of the chosen candidate is its prediction, bit for bit.
///
/// A bound sees the truth (readsTruth): the engine gives it the true states whatever the flight's sensing, and its
/// candidates fly in the flight's true wind, gusts included.
///
/// Simplifications: the search runs once (the truth does not change).

#include <deconflict/core/plan.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/model/wind.hpp>
#include <deconflict/sim/engine.hpp>
#include <deconflict/strategies/strategy.hpp>

#include <vector>

namespace deconflict::strategies {

class ClairvoyantStrategy final : public Strategy {
 public:
  struct Manoeuvre {
    double heading_offset_rad = 0.0;
    double elevation_offset_rad = 0.0;
    double return_s = 0.0;  ///< simulation time at which it heads back to the plan (infinity: never)
  };

  /// Parameters (strategy_params.clairvoyant): `lookahead_s` (20), `steps_per_sample` (2), `horizon_s` (the
  /// context's horizon, else 120). Throws std::invalid_argument naming an unknown key or a bad value.
  explicit ClairvoyantStrategy(const StrategyContext& context);
  std::string_view name() const noexcept override { return "clairvoyant"; }
  Provenance provenance() const noexcept override { return Provenance::kBound; }
  /// Empty: the bound is no strategy to tune, and its summaries have always listed no parameters.
  ParameterList parameters() const override { return {}; }
  core::StrategyOutput decide(const core::StrategyInput& input) override;
  core::PlanSample plannedAt(double t_s) const noexcept override { return plan_.at(t_s); }
  bool readsTruth() const noexcept override { return true; }

  /// After the first decision: the manoeuvre chosen and the d_min it predicted.
  const Manoeuvre& chosen() const noexcept { return chosen_; }
  double predictedDMin() const noexcept { return predicted_d_min_m_; }
  int candidatesTried() const noexcept { return tried_; }

 private:
  struct Command {
    double heading_rad, elevation_rad;
    bool returning;
  };
  class Candidate;
  Command command(const Manoeuvre& m, double t_s, const Vec3& position_m) const noexcept;
  double predict(const Manoeuvre& m, const core::StrategyInput& input) const;
  void search(const core::StrategyInput& input);

  core::PlannedPath plan_;
  model::FixedWingLimits limits_;
  double t_sam_s_ = 1.0;
  double alert_m_ = 0.0;
  double horizon_s_ = 120.0;
  double lookahead_s_ = 20.0;
  int steps_per_sample_ = 2;
  sim::IntegrationPolicy policy_;
  std::vector<sim::IntruderSpec> truth_;
  model::WindField wind_;
  bool searched_ = false;
  Manoeuvre chosen_;
  double predicted_d_min_m_ = 0.0;
  int tried_ = 0;
};

}  // namespace deconflict::strategies
