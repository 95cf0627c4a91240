#pragma once
/// @file bands_observer.hpp
/// Bands over a flight (core/bands.hpp): at every decision, from what the strategy saw (as the alert monitor), the
/// bands of every dimension for instantaneous and kinematic manoeuvres, handed to a sink. It observes; it never
/// steers. Allocation-free per decision (the solver's buffers are sized once).

#include <deconflict/core/bands.hpp>
#include <deconflict/model/fixed_wing.hpp>
#include <deconflict/sim/engine.hpp>

#include <cstddef>

namespace deconflict::sim {

/// The bands' parameters for an airframe: the alert levels' volumes and times and their lookahead (alerting), and
/// the ranges and kinematic limits from the airframe's: speeds [speed_min, speed_max]; vertical speeds
/// +-speed_max sin(climb_max); altitudes flown to at speed_min sin(climb_max) (a rate held at every speed); the turn
/// at min(turn_rate_max, g tan(bank_max) / speed_mps); acceleration_max; a vertical acceleration of
/// speed_mps * elevation_rate_max (the elevation rate at this speed). `speed_mps` is the ownship's nominal speed.
core::BandsParams bandsParamsFor(const core::AlertingParams& alerting, const model::FixedWingLimits& limits,
                                 double speed_mps);

class BandsSink {
 public:
  virtual ~BandsSink() = default;
  /// The bands of one dimension at one decision, lowest value first.
  virtual void write(double t_s, core::BandDimension dimension, core::Manoeuvre manoeuvre, core::BandList bands) = 0;
};

class BandsObserver final : public Observer {
 public:
  /// Throws PreconditionError on invalid parameters.
  BandsObserver(const core::BandsParams& params, std::size_t intruders, BandsSink& sink);
  void onDecision(const DecisionView& d) override;

 private:
  core::BandsSolver solver_;
  BandsSink& sink_;
};

}  // namespace deconflict::sim
