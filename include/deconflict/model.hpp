#pragma once
/// @file model.hpp
/// Fixed-wing point-mass model (section VII, eqs 46-50) and intruder motion profiles.
///
/// Simplifications of the fixed-wing model: a point mass with no wind; speed changes only when a strategy asks
/// for it (ES never does), uniformly within an acceleration limit; bank and elevation respond to their commands
/// either ideally (T = 0: the angles move uniformly over the sample, within the rate limits) or as first-order
/// lags (eq 49); the turn rate follows the bank through eq 46d.

#include <deconflict/plan.hpp>
#include <deconflict/recorded.hpp>
#include <deconflict/types.hpp>

#include <vector>

namespace deconflict::model {

struct FixedWingLimits {
  double turn_rate_max_rad_s = degToRad(10.0);
  double elevation_rate_max_rad_s = degToRad(15.0);
  double bank_max_rad = degToRad(45.0);
  double climb_max_rad = degToRad(30.0);  ///< elevation command range [-dive_max, climb_max]
  double dive_max_rad = degToRad(30.0);
  double speed_min_mps = 40.0;            ///< for speed-changing strategies
  double speed_max_mps = 110.0;
  double acceleration_max_mps2 = 5.0;     ///< |dV/dt| limit for speed changes (not in the paper)
  double t_phi_s = 0.0;                   ///< bank time constant; 0 = ideal response
  double t_theta_s = 0.0;                 ///< elevation time constant; 0 = ideal response
  /// Throws PreconditionError naming the field, its value and the rule.
  void validate() const;
};

struct FixedWingState {
  Vec3 position_m = Vec3::Zero();
  double speed_mps = 0.0;
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
  double bank_rad = 0.0;
  Vec3 velocity() const noexcept { return velocityFrom(speed_mps, heading_rad, elevation_rad); }
};

/// The commands of one sample: what guidance asked for and what the limits let through.
struct CommandRecord {
  double turn_rate_requested_rad_s = 0.0;
  double turn_rate_applied_rad_s = 0.0;
  double bank_requested_rad = 0.0;   ///< atan(gamma_dot_requested V_h / g), before any clipping
  double bank_applied_rad = 0.0;     ///< after the turn-rate and bank limits (eq 50)
  double elevation_requested_rad = 0.0;
  double elevation_applied_rad = 0.0;
  double speed_requested_mps = 0.0;
  double speed_applied_mps = 0.0;
};

/// One UAV flown by guidance. Commands are set once per t_sam (setCommand), then step(dt) integrates
/// eqs 46a-46d with RK4.
class FixedWing {
 public:
  FixedWing() = default;
  /// Throws PreconditionError on bad limits, non-positive t_sam, or a non-finite / zero-speed state.
  FixedWing(const FixedWingLimits& limits, double t_sam_s, const FixedWingState& initial);

  /// Guidance to commands (docs/design.md section 4.9): gamma_dot = wrap(heading* - heading) / t_sam clipped,
  /// phi_com = atan(gamma_dot V_h / g) clipped, theta_com = elevation* clipped, speed within limits.
  /// Non-finite desired values throw PreconditionError.
  CommandRecord setCommand(double heading_rad, double elevation_rad, double speed_mps);

  /// Advances by dt with one RK4 step. No allocation.
  void step(double dt_s) noexcept;

  const FixedWingState& state() const noexcept { return state_; }
  const FixedWingLimits& limits() const noexcept { return limits_; }
  /// Current heading rate from eq 46d.
  double turnRate() const noexcept;

 private:
  FixedWingLimits limits_;
  double t_sam_s_ = 1.0;
  FixedWingState state_;
  double bank_command_ = 0.0;
  double elevation_command_ = 0.0;
  double elevation_rate_ = 0.0;  // ideal response: uniform rate over the sample
  double speed_rate_ = 0.0;
  double speed_command_ = 0.0;
};

/// The UAV `duration_s` ahead of `start` with its commands held, integrated in steps of `step_s` (whole steps,
/// then one partial step): the state a sample's own integration passes through.
FixedWing flownAhead(const FixedWing& start, double step_s, double duration_s) noexcept;

/// Kinds of unknown intruder motion.
enum class MotionKind {
  kConstantVelocity,
  kConstantTurn,   ///< constant horizontal turn rate, constant climb rate and horizontal speed
};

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
