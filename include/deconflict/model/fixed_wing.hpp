#pragma once
/// @file fixed_wing.hpp
/// Fixed-wing point-mass model (section VII, eqs 46-50).
///
/// Simplifications of the fixed-wing model: a point mass; speed changes only when a strategy asks for it (ES never
/// does), uniformly within an acceleration limit; bank and elevation respond to their commands either ideally
/// (T = 0: the angles move uniformly over the sample, within the rate limits) or as first-order lags (eq 49); the
/// turn rate follows the bank through eq 46d. Speed, heading and elevation are those of the velocity through the
/// air; in a wind (wind.hpp) the ground position moves with that velocity plus the wind, whose integral is exact,
/// and the wind does not disturb the attitude.

#include <deconflict/model/wind.hpp>
#include <deconflict/types.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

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
  /// The turn rate the airframe can hold at horizontal speed `speed_h_mps` (> 0): the rate limit, or the bank
  /// limit's g tan(bank_max) / V_h where that is lower.
  double turnRateMaxAt(double speed_h_mps) const noexcept {
    return std::min(turn_rate_max_rad_s, kGravity * std::tan(bank_max_rad) / speed_h_mps);
  }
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

  /// Advances by dt with one RK4 step (the air-relative motion), plus the wind's exact displacement over the step.
  /// No allocation.
  void step(double dt_s) noexcept;

  /// Flies in `wind` from time t_s on (null: still air). The wind must outlive the model and its copies.
  void setWind(const WindField* wind, double t_s) noexcept;
  /// Re-anchors the model's clock, which step() advances, at an exact time (time is step count times step).
  void setTime(double t_s) noexcept { time_s_ = t_s; }
  double time() const noexcept { return time_s_; }
  /// Puts the airframe on a recorded state at time t (a replay of a recording): the position, the air velocity whose
  /// ground velocity in the wind now is `ground_velocity_mps`, and the bank of a coordinated turn at
  /// `heading_rate_rad_s`. The commands in force are kept. No allocation.
  void placeOn(double t_s, const Vec3& position_m, const Vec3& ground_velocity_mps, double heading_rate_rad_s) noexcept;
  /// Velocity over the ground: state().velocity() (through the air, kept from the last step: no trigonometry here)
  /// plus the wind now.
  Vec3 groundVelocity() const noexcept;

  const FixedWingState& state() const noexcept { return state_; }
  const FixedWingLimits& limits() const noexcept { return limits_; }
  /// Current heading rate from eq 46d.
  double turnRate() const noexcept;

 private:
  // The trigonometry of the last argument, recomputed only when the argument's bits change (bits, not ==: sin(-0)
  // is -0). step()'s stages and steps repeat arguments.
  struct TrigMemo {
    std::uint64_t bits = 0;
    bool valid = false;
    double sin = 0.0, cos = 0.0, tan = 0.0;
    bool same(double x) noexcept {
      const auto b = std::bit_cast<std::uint64_t>(x);
      const bool hit = valid && b == bits;
      bits = b;
      valid = true;
      return hit;
    }
    const TrigMemo& sinCos(double x) noexcept {
      if (!same(x)) {
        sin = std::sin(x);
        cos = std::cos(x);
      }
      return *this;
    }
    double tanOf(double x) noexcept {
      if (!same(x)) tan = std::tan(x);
      return tan;
    }
    bool holds(double x) const noexcept { return valid && std::bit_cast<std::uint64_t>(x) == bits; }
  };
  // air_velocity_ = state_.velocity(), through the memos (the same bits).
  void updateAirVelocity() noexcept;

  FixedWingLimits limits_;
  double t_sam_s_ = 1.0;
  FixedWingState state_;
  double bank_command_ = 0.0;
  double elevation_command_ = 0.0;
  double elevation_rate_ = 0.0;  // ideal response: uniform rate over the sample
  double speed_rate_ = 0.0;
  double speed_command_ = 0.0;
  const WindField* wind_ = nullptr;  // null: still air
  double time_s_ = 0.0;              // for the wind only
  // step()'s, kept from step to step: each ends holding the new state's angles (updateAirVelocity), whose sincos
  // the next step's first stage reuses.
  TrigMemo heading_trig_, elevation_trig_, bank_tan_;
  Vec3 air_velocity_ = Vec3::Zero();
};

/// The UAV `duration_s` ahead of `start` with its commands held, integrated in steps of `step_s` (whole steps,
/// then one partial step): the state a sample's own integration passes through.
FixedWing flownAhead(const FixedWing& start, double step_s, double duration_s) noexcept;

}  // namespace deconflict::model
