#pragma once
/// @file intruder_motion.hpp
/// An intruder's true motion: closed form, or recorded. The ownship never sees it directly, only the positions
/// and velocities it produces (the clairvoyant bound alone reads it).

#include <deconflict/recorded.hpp>
#include <deconflict/types.hpp>

#include <vector>

namespace deconflict::model {

/// An intruder's true motion, in closed form: a constant-turn-rate helix (a line when the rate is 0) plus an
/// acceleration vector a0 cos(2 pi t / period) (the paper's "unknown acceleration" 2 cos(pi t / 60) with
/// period 120 s). The ownship never sees the acceleration, only the resulting positions and velocities.
///
/// Or, when `records` is not empty, a recorded motion (e.g. from a DAIDALUS .daa file): the intruder follows its
/// timed records along the curve of recorded.hpp (cubic Hermite between records, exact at them, constant velocity
/// before the first and after the last), and every closed-form field must keep its default.
struct IntruderMotion {
  Vec3 position_m = Vec3::Zero();      ///< at t = 0
  Vec3 velocity_mps = Vec3::Zero();    ///< at t = 0, before the oscillating term (which starts at 0 velocity)
  double heading_rate_rad_s = 0.0;
  Vec3 acceleration_mps2 = Vec3::Zero();
  double acceleration_period_s = 120.0;
  /// A further piecewise-linear acceleration profile (constant jerk between knots), added to the motion above:
  /// knot k holds the acceleration at t = k * acceleration_knot_interval_s; after the last knot it stays at that
  /// value. Empty: none. One knot: a constant acceleration (e.g. along the velocity). Zero before t = 0.
  std::vector<Vec3> acceleration_knots_mps2;
  double acceleration_knot_interval_s = 10.0;
  /// Recorded states in scenario time; empty: the closed-form motion above.
  std::vector<TimedState> records;

  /// Throws PreconditionError naming the field on non-finite values or a non-positive period; for a recorded
  /// motion, on records validateRecords refuses or a closed-form field changed from its default.
  void validate() const;
  /// Position and velocity at time t, exactly. No allocation.
  void stateAt(double t_s, Vec3& position_m, Vec3& velocity_mps) const noexcept;
  /// True acceleration at time t (turn plus oscillating term, or the recorded curve's), exactly. For traces and
  /// tests; the ownship never sees it.
  Vec3 accelerationAt(double t_s) const noexcept;
};

}  // namespace deconflict::model
