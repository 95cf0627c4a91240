#pragma once
/// @file wind.hpp
/// The wind every aircraft of a flight flies in: a constant vector plus gusts, the same at every point (the
/// aircraft of an encounter are a few kilometres apart, far less than a gust's length), a function of time only.
/// The gusts are given as knots at a fixed step, linear in between, so that the wind is continuous for the RK4
/// sub-steps and the closest-approach refinement; its integral (the drift of the air mass since t = 0) is exact.
/// sim builds the gust knots (a Gauss-Markov process, sim/sensing.hpp); this is only the field.
///
/// Simplifications: no spatial variation, no wind shear with height, no turbulence on the attitude (the point-mass
/// model has none to disturb).

#include <deconflict/types.hpp>

#include <vector>

namespace deconflict::model {

class WindField {
 public:
  /// Calm: no wind at any time.
  WindField() = default;
  /// `constant_mps` plus the gust knots, knot k at t = k step_s (k >= 0), linear in between; before t = 0 the first
  /// knot's value, after the last knot the last's. Throws PreconditionError on a non-finite value or a step <= 0
  /// with knots.
  WindField(const Vec3& constant_mps, double step_s, std::vector<Vec3> gust_knots_mps);

  /// No wind at all: the engine and the model then take exactly the paths of still air.
  bool calm() const noexcept { return calm_; }
  const Vec3& constant() const noexcept { return constant_; }
  double step() const noexcept { return step_s_; }
  const std::vector<Vec3>& gustKnots() const noexcept { return knots_; }

  /// The wind at time t. No allocation.
  Vec3 velocityAt(double t_s) const noexcept;
  /// Its integral from 0 to t (negative for t < 0): how far the air mass has moved since t = 0. Exact for the
  /// piecewise-linear gusts. No allocation.
  Vec3 displacementAt(double t_s) const noexcept;
  /// Adds the air mass's motion to a state that moves with it (an intruder's true motion through the air):
  /// position + displacementAt(t), velocity + velocityAt(t).
  void carry(double t_s, Vec3& position_m, Vec3& velocity_mps) const noexcept;

 private:
  Vec3 constant_ = Vec3::Zero();
  double step_s_ = 0.0;
  std::vector<Vec3> knots_;
  std::vector<Vec3> cumulative_;  // integral of the gusts from 0 to knot k
  bool calm_ = true;
};

}  // namespace deconflict::model
