// ORCA in 3-D, published (RVO2-3D, Apache-2.0): our own code of the public algorithm. The half-space of each
// neighbour from the truncated velocity obstacle, then the incremental LP (3-D / 2-D / 1-D) with the
// least-violation fallback (linearProgram4). The fixed-wing model then tracks the new velocity's heading and
// elevation within its limits, and its speed within the speed limits: ORCA itself assumes the velocity changes
// at once, which a fixed-wing UAV cannot do.
#include "baseline_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deconflict::strategies {

namespace {
// Squared sines (dimensionless: products of unit vectors) below this count as parallel. RVO2-3D uses 1e-5 in
// float; in double 1e-12 keeps the same meaning (nearly parallel) at far better resolution.
constexpr double kParallel = 1e-12;

struct Line {
  Vec3 point;
  Vec3 direction;
};

bool lp1(const OrcaPlane* planes, std::size_t plane_no, const Line& line, double radius, const Vec3& opt,
         bool direction_opt, Vec3& result) noexcept {
  const double dot = line.point.dot(line.direction);
  const double discriminant = dot * dot + radius * radius - line.point.squaredNorm();
  if (discriminant < 0.0) return false;  // the max-speed ball misses the line
  const double sq = std::sqrt(discriminant);
  double t_left = -dot - sq;
  double t_right = -dot + sq;
  for (std::size_t i = 0; i < plane_no; ++i) {
    const double numerator = (planes[i].point - line.point).dot(planes[i].normal);
    const double denominator = line.direction.dot(planes[i].normal);
    if (denominator * denominator <= kParallel) {  // line parallel to plane i
      if (numerator > 0.0) return false;
      continue;
    }
    const double t = numerator / denominator;
    if (denominator >= 0.0) t_left = std::max(t_left, t);
    else t_right = std::min(t_right, t);
    if (t_left > t_right) return false;
  }
  if (direction_opt) {
    result = line.point + (opt.dot(line.direction) > 0.0 ? t_right : t_left) * line.direction;
  } else {
    const double t = line.direction.dot(opt - line.point);
    result = line.point + std::clamp(t, t_left, t_right) * line.direction;
  }
  return true;
}

bool lp2(const OrcaPlane* planes, std::size_t plane_no, double radius, const Vec3& opt, bool direction_opt,
         Vec3& result) noexcept {
  const OrcaPlane& plane = planes[plane_no];
  const double plane_dist = plane.point.dot(plane.normal);
  const double plane_dist_sq = plane_dist * plane_dist;
  const double radius_sq = radius * radius;
  if (plane_dist_sq > radius_sq) return false;  // the max-speed ball misses the plane
  const double plane_radius_sq = radius_sq - plane_dist_sq;
  const Vec3 plane_center = plane_dist * plane.normal;
  if (direction_opt) {
    const Vec3 on_plane = opt - opt.dot(plane.normal) * plane.normal;
    const double len_sq = on_plane.squaredNorm();
    result = len_sq <= kParallel ? plane_center : Vec3(plane_center + std::sqrt(plane_radius_sq / len_sq) * on_plane);
  } else {
    result = opt + (plane.point - opt).dot(plane.normal) * plane.normal;
    if (result.squaredNorm() > radius_sq) {
      const Vec3 off = result - plane_center;
      const double off_sq = off.squaredNorm();
      result = off_sq > 0.0 ? Vec3(plane_center + std::sqrt(plane_radius_sq / off_sq) * off) : plane_center;
    }
  }
  for (std::size_t i = 0; i < plane_no; ++i) {
    if (planes[i].normal.dot(planes[i].point - result) > 0.0) {
      const Vec3 cross = planes[i].normal.cross(plane.normal);
      if (cross.squaredNorm() <= kParallel) return false;  // parallel, and plane i rules plane_no out
      Line line;
      line.direction = cross.normalized();
      const Vec3 line_normal = line.direction.cross(plane.normal);
      line.point = plane.point + ((planes[i].point - plane.point).dot(planes[i].normal) / line_normal.dot(planes[i].normal)) *
                                     line_normal;
      if (!lp1(planes, i, line, radius, opt, direction_opt, result)) return false;
    }
  }
  return true;
}

std::size_t lp3(const OrcaPlane* planes, std::size_t count, double radius, const Vec3& opt, bool direction_opt,
                Vec3& result) noexcept {
  if (direction_opt) result = opt * radius;
  else if (opt.squaredNorm() > radius * radius) result = opt.normalized() * radius;
  else result = opt;
  for (std::size_t i = 0; i < count; ++i) {
    if (planes[i].normal.dot(planes[i].point - result) > 0.0) {
      const Vec3 before = result;
      if (!lp2(planes, i, radius, opt, direction_opt, result)) {
        result = before;
        return i;
      }
    }
  }
  return count;
}

// Least violation: minimise the largest distance by which a half-space is violated, from plane `begin` on.
void lp4(const OrcaPlane* planes, std::size_t count, std::size_t begin, double radius, OrcaPlane* scratch,
         Vec3& result) noexcept {
  double distance = 0.0;
  for (std::size_t i = begin; i < count; ++i) {
    if (planes[i].normal.dot(planes[i].point - result) > distance) {
      std::size_t n = 0;
      for (std::size_t j = 0; j < i; ++j) {
        OrcaPlane plane;
        const Vec3 cross = planes[j].normal.cross(planes[i].normal);
        if (cross.squaredNorm() <= kParallel) {
          if (planes[i].normal.dot(planes[j].normal) > 0.0) continue;  // same direction
          plane.point = 0.5 * (planes[i].point + planes[j].point);     // opposite directions
        } else {
          const Vec3 line_normal = cross.cross(planes[i].normal);
          plane.point = planes[i].point +
                        ((planes[j].point - planes[i].point).dot(planes[j].normal) / line_normal.dot(planes[j].normal)) *
                            line_normal;
        }
        plane.normal = (planes[j].normal - planes[i].normal).normalized();
        scratch[n++] = plane;
      }
      const Vec3 before = result;
      // In exact arithmetic this cannot fail (the current result is feasible for the projected planes); on
      // round-off the current result is kept, as RVO2-3D does.
      if (lp3(scratch, n, radius, planes[i].normal, true, result) < n) result = before;
      distance = planes[i].normal.dot(planes[i].point - result);
    }
  }
}

}  // namespace

OrcaPlane orcaHalfSpace(const Vec3& p, const Vec3& own_velocity, const Vec3& w_rel, double radius, double tau,
                        double time_step, double responsibility, Vec3* u_out) noexcept {
  const double dist_sq = p.squaredNorm();
  const double r_sq = radius * radius;
  OrcaPlane plane;
  Vec3 u;
  // Any unit vector serves when a direction is undefined (W exactly at a centre): the constraint is then a
  // push of the right size in some direction rather than a NaN.
  auto unitOr = [](const Vec3& x, const Vec3& fallback) { const double n = x.norm(); return n > 0.0 ? Vec3(x / n) : fallback; };
  const Vec3 fallback = unitOr(-p, Vec3::UnitX());
  if (dist_sq > r_sq) {
    // No collision yet: the truncated cone.
    const double inv_tau = 1.0 / tau;
    const Vec3 w = w_rel - inv_tau * p;  // from the cut-off centre to W
    const double w_len_sq = w.squaredNorm();
    const double dot = w.dot(p);
    if (dot < 0.0 && dot * dot > r_sq * w_len_sq) {
      // Nearest the cut-off sphere.
      const double w_len = std::sqrt(w_len_sq);
      const Vec3 unit_w = unitOr(w, fallback);
      plane.normal = unit_w;
      u = (radius * inv_tau - w_len) * unit_w;
    } else {
      // Nearest the cone's side.
      const double a = dist_sq;
      const double b = p.dot(w_rel);
      const double c = w_rel.squaredNorm() - p.cross(w_rel).squaredNorm() / (dist_sq - r_sq);
      const double t = (b + std::sqrt(std::max(b * b - a * c, 0.0))) / a;
      const Vec3 ww = w_rel - t * p;
      const double ww_len = ww.norm();
      Vec3 unit_w = unitOr(ww, Vec3::Zero());
      if (ww_len == 0.0) {
        // W exactly on the cone's axis (exact head-on): every side is nearest. Take the cone's normal on the
        // horizontal right of P (the core's head-on tie-break), tilted back by the half-angle delta, so that
        // W + u is on the cone: u = |W| sin(delta) (cos(delta) right - sin(delta) P / |P|).
        Vec3 right = p.cross(Vec3::UnitZ());
        if (right.squaredNorm() == 0.0) right = p.cross(Vec3::UnitX());  // vertical P: any normal
        const double sin_d = radius / std::sqrt(dist_sq);
        const double cos_d = std::sqrt(1.0 - sin_d * sin_d);
        unit_w = cos_d * right.normalized() - sin_d * p.normalized();
      }
      plane.normal = unit_w;
      u = (radius * t - ww_len) * unit_w;
    }
  } else {
    // Already overlapping: leave within one time step.
    const double inv_dt = 1.0 / time_step;
    const Vec3 w = w_rel - inv_dt * p;
    const double w_len = w.norm();
    const Vec3 unit_w = unitOr(w, fallback);
    plane.normal = unit_w;
    u = (radius * inv_dt - w_len) * unit_w;
  }
  plane.point = own_velocity + responsibility * u;
  if (u_out != nullptr) *u_out = u;
  return plane;
}

bool orcaSolve(const OrcaPlane* planes, std::size_t count, double max_speed, const Vec3& preferred, OrcaPlane* scratch,
               Vec3& result) noexcept {
  const std::size_t failed = lp3(planes, count, max_speed, preferred, false, result);
  if (failed < count) {
    lp4(planes, count, failed, max_speed, scratch, result);
    return false;
  }
  return true;
}

OrcaParams OrcaParams::fromContext(const StrategyContext& context) {
  OrcaParams p;
  detail::ParamReader r(context, "orca");
  r.readPositive("neighbor_dist_m", p.neighbor_dist_m);
  r.readWholeNonNegative("max_neighbors", p.max_neighbors);
  r.readPositive("time_horizon_s", p.time_horizon_s);
  r.readNonNegative("radius_m", p.radius_m);
  r.readNonNegative("max_speed_mps", p.max_speed_mps);
  r.readUnitInterval("responsibility", p.responsibility);
  r.readNonNegative("return_gain_1_s", p.return_gain_1_s);
  r.finish();
  return p;
}

ParameterList OrcaParams::list() const {
  return {{"neighbor_dist_m", neighbor_dist_m}, {"max_neighbors", max_neighbors},
          {"time_horizon_s", time_horizon_s},   {"radius_m", radius_m},
          {"max_speed_mps", max_speed_mps},     {"responsibility", responsibility},
          {"return_gain_1_s", return_gain_1_s}};
}

OrcaStrategy::OrcaStrategy(const StrategyContext& context)
    : params_(OrcaParams::fromContext(context)),
      plan_(context.plan),
      limits_(context.limits),
      t_sam_s_(context.guidance.t_sam_s),
      radius_m_(params_.radius_m > 0.0 ? params_.radius_m : context.guidance.avoidance.r_safe_m),
      max_speed_mps_(params_.max_speed_mps > 0.0 ? params_.max_speed_mps : context.limits.speed_max_mps),
      lookahead_s_(context.guidance.avoidance.lookahead_s),
      max_neighbors_(params_.max_neighbors > 0
                         ? std::min(static_cast<std::size_t>(params_.max_neighbors), context.max_intruders)
                         : context.max_intruders),
      planes_(context.max_intruders),
      scratch_(context.max_intruders),
      neighbors_(context.max_intruders),
      volume_(detail::strategyVolume(context, radius_m_ / context.guidance.avoidance.r_safe_m)) {
  // params() reports the values in use, derived ones included.
  params_.radius_m = radius_m_;
  params_.max_speed_mps = max_speed_mps_;
  params_.max_neighbors = static_cast<int>(max_neighbors_);
}

core::StrategyOutput OrcaStrategy::decide(const core::StrategyInput& input) {
  detail::checkInput("OrcaStrategy::decide", input, planes_.size());
  const Vec3& p_a = input.own.position_m;
  const Vec3& v_a = input.own.velocity_mps;

  // Neighbours within the neighbour distance, nearest first, at most max_neighbors (insertion into the
  // preallocated buffer, as RVO2's k-d tree query keeps the nearest).
  std::size_t n = 0;
  const double range_sq = params_.neighbor_dist_m * params_.neighbor_dist_m;
  for (std::size_t i = 0; i < input.intruders.size(); ++i) {
    const double d_sq = (input.intruders[i].position_m - p_a).squaredNorm();
    if (d_sq >= range_sq) continue;
    // A neighbour whose closest approach is beyond the lookahead is no conflict yet.
    if (!detail::withinLookahead(input.intruders[i].position_m - p_a, input.intruders[i].velocity_mps - v_a, lookahead_s_))
      continue;
    std::size_t k = 0;
    if (n < max_neighbors_) {
      k = n++;
    } else if (n > 0 && d_sq < neighbors_[n - 1].first) {
      k = n - 1;  // replaces the farthest kept
    } else {
      continue;
    }
    neighbors_[k] = {d_sq, i};
    while (k > 0 && neighbors_[k - 1].first > neighbors_[k].first) {
      std::swap(neighbors_[k - 1], neighbors_[k]);
      --k;
    }
  }
  bool inside = false;
  for (std::size_t j = 0; j < n; ++j) {
    const core::IntruderState& b = input.intruders[neighbors_[j].second];
    if (volume_.kind == core::VolumeKind::kSphere) {
      planes_[j] = orcaHalfSpace(b.position_m - p_a, v_a, v_a - b.velocity_mps, radius_m_, params_.time_horizon_s,
                                 t_sam_s_, params_.responsibility);
      inside = inside || neighbors_[j].first <= radius_m_ * radius_m_;
      continue;
    }
    // Another volume: the sphere's half-space in T-space (baseline_common.hpp, SurrogateMap), taken back. A half-space
    // (T v - q) . n >= 0 of T-space velocities is (v - T^-1 q) . (T n) >= 0 of ours (T is diagonal).
    const detail::SurrogateMap m = detail::surrogateAgainst(volume_, b.velocity_mps, max_speed_mps_);
    const Vec3 p_t = m.to(b.position_m - p_a);
    const OrcaPlane t = orcaHalfSpace(p_t, m.to(v_a), m.to(v_a - b.velocity_mps), m.radius_m, params_.time_horizon_s,
                                      t_sam_s_, params_.responsibility);
    planes_[j] = {m.from(t.point), m.to(t.normal).normalized()};
    inside = inside || p_t.squaredNorm() <= m.radius_m * m.radius_m;
  }

  Vec3 preferred = plan_.returnVelocity(input.t_s, t_sam_s_, p_a, params_.return_gain_1_s);
  Vec3 v_new = preferred;
  const bool feasible = orcaSolve(planes_.data(), n, max_speed_mps_, preferred, scratch_.data(), v_new);

  core::StrategyOutput out = detail::outputFromVelocity(v_new, v_a, detail::clampSpeed(v_new.norm(), limits_));
  out.plan_time_s = input.t_s;
  if (preferred.squaredNorm() > max_speed_mps_ * max_speed_mps_) preferred = preferred.normalized() * max_speed_mps_;
  // Avoiding when a half-space moved the velocity off the (speed-capped) preferred one. 1e-9 m/s is round-off
  // of the LP at these speeds.
  if ((v_new - preferred).norm() > 1e-9) {
    out.phase = core::Phase::kAvoiding;
    out.conflict = true;
    out.mode = std::abs(elevationOf(v_new) - elevationOf(preferred)) > 1e-9 ? core::Mode::kCombined
                                                                            : core::Mode::kHorizontal;
    if (!feasible) out.status = core::Status::kInfeasible;
  }
  if (volume_.kind != core::VolumeKind::kSphere && out.status == core::Status::kOk) {
    // The velocity flown (its speed within the model's limits) must keep every half-space, or the answer is not ok.
    // 1e-9 m/s is the LP's round-off (above); over the horizon it is well under the 1e-6 m of the property.
    const Vec3 flown = velocityFrom(out.speed_mps, out.heading_rad, out.elevation_rad);
    for (std::size_t j = 0; j < n; ++j)
      if (planes_[j].normal.dot(planes_[j].point - flown) > 1e-9) out.status = core::Status::kInfeasible;
  }
  if (inside) out.status = core::Status::kInside;
  return out;
}

}  // namespace deconflict::strategies
