#include <deconflict/core/plan.hpp>

#include <string>
#include <utility>

namespace deconflict::core {

PlannedPath::PlannedPath(const Vec3& position_m, const Vec3& velocity_mps, double heading_rate_rad_s) {
  requireFinite("PlannedPath", "position_m", position_m);
  requireFinite("PlannedPath", "velocity_mps", velocity_mps);
  requireFinite("PlannedPath", "heading_rate_rad_s", heading_rate_rad_s);
  if (velocity_mps.norm() <= 0.0)
    detail::throwPrecondition("PlannedPath", "velocity_mps = " + detail::str(velocity_mps) + " must be nonzero");
  p0_ = position_m;
  speed_ = velocity_mps.norm();
  heading0_ = headingOf(velocity_mps);
  elevation_ = elevationOf(velocity_mps);
  heading_rate_ = heading_rate_rad_s;
}

PlannedPath::PlannedPath(std::vector<TimedState> records) {
  validateRecords("PlannedPath", "records", records);
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (records[k].velocity_mps.norm() <= 0.0) {
      detail::throwPrecondition("PlannedPath", "records[" + std::to_string(k) + "].velocity_mps = " +
                                                   detail::str(records[k].velocity_mps) + " must be nonzero");
    }
  }
  records_ = std::make_shared<const std::vector<TimedState>>(std::move(records));
  const TimedState& first = records_->front();
  p0_ = first.position_m;
  speed_ = first.velocity_mps.norm();
  heading0_ = headingOf(first.velocity_mps);
  elevation_ = elevationOf(first.velocity_mps);
  heading_rate_ = headingRateAt(first.t_s);
}

PlanSample PlannedPath::at(double t_s) const noexcept {
  if (records_) {
    const RecordedSample r = recordedAt(*records_, t_s);
    PlanSample s;
    s.position_m = r.position_m;
    s.velocity_mps = r.velocity_mps;
    s.heading_rad = headingOf(r.velocity_mps);
    s.elevation_rad = elevationOf(r.velocity_mps);
    return s;
  }
  const double v_h = speed_ * std::cos(elevation_);
  const double half_turn = 0.5 * heading_rate_ * t_s;
  // Chord of the helix: 2 sin(w t / 2) / w -> t as w -> 0, written so that it stays exact for a line.
  const double chord = heading_rate_ == 0.0 ? t_s : 2.0 * std::sin(half_turn) / heading_rate_;
  const double mid_heading = heading0_ + half_turn;
  PlanSample s;
  s.position_m = p0_ + Vec3(v_h * chord * std::cos(mid_heading), v_h * chord * std::sin(mid_heading),
                            speed_ * std::sin(elevation_) * t_s);
  s.heading_rad = wrapAngle(heading0_ + heading_rate_ * t_s);
  s.elevation_rad = elevation_;
  s.velocity_mps = velocityFrom(speed_, s.heading_rad, elevation_);
  return s;
}

double PlannedPath::headingRateAt(double t_s) const noexcept {
  if (!records_) return heading_rate_;
  return recordedAt(*records_, t_s).headingRate();
}

Vec3 PlannedPath::returnVelocity(double t_s, double t_sam_s, const Vec3& position_m, double gain_1_s) const noexcept {
  return at(t_s + t_sam_s).velocity_mps + gain_1_s * (at(t_s).position_m - position_m);
}

}  // namespace deconflict::core
