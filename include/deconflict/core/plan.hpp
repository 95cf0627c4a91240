#pragma once
/// @file plan.hpp
/// A planned path: the nominal motion from an initial state at constant speed, heading rate and climb
/// angle, i.e. a helix about a vertical axis, or a straight line when the heading rate is zero. Or a recorded
/// path (e.g. the ownship of a DAIDALUS .daa file): timed records followed along the curve of recorded.hpp.

#include <deconflict/recorded.hpp>
#include <deconflict/types.hpp>

#include <memory>
#include <vector>

namespace deconflict::core {

struct PlanSample {
  Vec3 position_m;
  Vec3 velocity_mps;
  double heading_rad = 0.0;
  double elevation_rad = 0.0;
};

class PlannedPath {
 public:
  PlannedPath() = default;
  /// Throws PreconditionError on non-finite input or zero speed.
  PlannedPath(const Vec3& position_m, const Vec3& velocity_mps, double heading_rate_rad_s);
  /// A recorded path; plan time is the records' time. Throws PreconditionError on records validateRecords
  /// refuses or a record of zero speed. Copies of the path share the records.
  explicit PlannedPath(std::vector<TimedState> records);

  /// The planned state at plan time t (seconds from the start); closed form, any t. No allocation.
  PlanSample at(double t_s) const noexcept;

  /// The velocity that flies the plan and pulls back onto it: v_plan(t + t_sam) + k (p_plan(t) - p). On the plan
  /// it is the planned velocity one sample ahead, which the ideal-response model then flies exactly; off it the
  /// position error decays with a time constant of about 1 / k. Used by ES's nominal flight and the baselines.
  Vec3 returnVelocity(double t_s, double t_sam_s, const Vec3& position_m, double gain_1_s) const noexcept;

  /// The planned heading rate: the helix's constant rate; for a recorded path, the rate at its first record
  /// (callers that fly a recorded path for long want headingRateAt).
  double headingRate() const noexcept { return heading_rate_; }
  /// The planned heading rate at plan time t: headingRate() for the helix, the local rate of a recorded path.
  double headingRateAt(double t_s) const noexcept;
  /// The planned speed: the helix's constant speed; for a recorded path, the speed of its first record (the
  /// speed the ownship starts at and, under ES, keeps).
  double speed() const noexcept { return speed_; }
  /// True for a recorded path.
  bool recorded() const noexcept { return records_ != nullptr; }

 private:
  Vec3 p0_ = Vec3::Zero();
  double speed_ = 1.0;
  double heading0_ = 0.0;
  double elevation_ = 0.0;
  double heading_rate_ = 0.0;
  std::shared_ptr<const std::vector<TimedState>> records_;  // null: the closed form above
};

}  // namespace deconflict::core
