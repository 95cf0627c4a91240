// Prediction over a set (include/deconflict/robust/prediction.hpp): intruder tubes, the ownship in the head, the
// clearance between them.
#include <deconflict/robust/prediction.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace deconflict::robust {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kMaxRootIterations = 60;
// A held command counts as reached when the heading is within this of its target: the model then flies straight
// on (its next turn command is below 1e-12 rad/s), and the rest of the path is a line.
constexpr double kReachedHeadingRad = 1e-12;
// The tracking law has converged onto the plan when within these of it; the rest of the path is the plan's. A
// metre and a milliradian are far below what the prediction is used to resolve (tubes of tens of metres).
constexpr double kOnPlanM = 1.0;
constexpr double kOnPlanRad = 1e-3;

double sinc(double u) noexcept {
  if (std::abs(u) < 1e-4) {
    const double u2 = u * u;
    return 1.0 - u2 / 6.0 + u2 * u2 / 120.0;
  }
  return std::sin(u) / u;
}

// Moves `from` at `rate` for `elapsed`, stopping at `target` (the model's ideal response).
double towards(double from, double target, double rate, double elapsed) noexcept {
  const double v = from + rate * elapsed;
  if (rate > 0.0) return std::min(v, target);
  if (rate < 0.0) return std::max(v, target);
  return from;
}

// One axis of the deviation bound: a s^2 / 2 up to s = dv / a, then dv (s - dv / (2 a)); and its rate.
void axisDeviation(double a, double dv, double s, double& r, double& rate) noexcept {
  if (!(a > 0.0) || !(dv > 0.0)) {
    r = rate = 0.0;
    return;
  }
  const double t = dv / a;
  if (s <= t) {
    r = 0.5 * a * s * s;
    rate = a * s;
  } else {
    r = dv * (s - 0.5 * t);
    rate = dv;
  }
}

}  // namespace

void TubeParams::validate() const {
  constexpr const char* kFn = "TubeParams::validate";
  for (const auto& [name, x] : {std::pair{"horizontal_acceleration_mps2", horizontal_acceleration_mps2},
                                std::pair{"vertical_acceleration_mps2", vertical_acceleration_mps2},
                                std::pair{"horizontal_velocity_mps", horizontal_velocity_mps},
                                std::pair{"vertical_velocity_mps", vertical_velocity_mps},
                                std::pair{"sigma_scale", sigma_scale}}) {
    requireFinite(kFn, name, x);
    if (!(x >= 0.0)) detail::throwPrecondition(kFn, std::string(name) + " = " + detail::str(x) + " must be >= 0");
  }
}

double deviationRadius(const TubeParams& tube, double s) noexcept {
  double rh, dh, rv, dv;
  axisDeviation(tube.horizontal_acceleration_mps2, tube.horizontal_velocity_mps, s, rh, dh);
  axisDeviation(tube.vertical_acceleration_mps2, tube.vertical_velocity_mps, s, rv, dv);
  return std::sqrt(rh * rh + rv * rv);
}

TubeRadius tubeRadius(const TubeParams& tube, const MotionEstimate& e, double s) noexcept {
  double rh, dh, rv, dv;
  axisDeviation(tube.horizontal_acceleration_mps2, tube.horizontal_velocity_mps, s, rh, dh);
  axisDeviation(tube.vertical_acceleration_mps2, tube.vertical_velocity_mps, s, rv, dv);
  const double dev = std::sqrt(rh * rh + rv * rv);
  TubeRadius r;
  r.r_m = dev;
  r.rate_mps = dev > 0.0 ? (rh * dh + rv * dv) / dev : 0.0;
  const double k = tube.sigma_scale;
  r.r_m += k * (e.position_sigma_m + e.velocity_sigma_mps * s + 0.5 * e.acceleration_sigma_mps2 * s * s);
  r.rate_mps += k * (e.velocity_sigma_mps + e.acceleration_sigma_mps2 * s);
  return r;
}

// ---- sampled paths ------------------------------------------------------------------------------------------------

SampledPath::SampledPath(std::size_t capacity, double ds_s) : p_(capacity, Vec3::Zero()), v_(capacity, Vec3::Zero()), ds_(ds_s) {}

void SampledPath::at(double s, Vec3& position_m, Vec3& velocity_mps) const noexcept {
  if (n_ < 2) {
    position_m = p_[0];
    velocity_mps = v_[0];
    return;
  }
  const double x = std::clamp(s / ds_, 0.0, static_cast<double>(n_ - 1));
  const std::size_t k = std::min(static_cast<std::size_t>(x), n_ - 2);
  const double u = x - static_cast<double>(k);
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
  position_m = h00 * p_[k] + (h10 * ds_) * v_[k] + h01 * p_[k + 1] + (h11 * ds_) * v_[k + 1];
  velocity_mps = (d00 / ds_) * p_[k] + d10 * v_[k] + (d01 / ds_) * p_[k + 1] + d11 * v_[k + 1];
}

void predictIntruder(const MotionEstimate& e, MotionModel m, const TubeParams& tube, std::size_t nodes,
                     IntruderPrediction& out) noexcept {
  out.model = m;
  out.estimate = &e;
  out.tube_params = tube;
  out.path.resize(nodes);
  for (std::size_t k = 0; k < nodes; ++k) {
    const double s = static_cast<double>(k) * out.path.ds();
    predictState(e, m, s, out.path.position(k), out.path.velocity(k));
    out.tube[k] = tubeRadius(tube, e, s);
  }
}

// ---- clearance ----------------------------------------------------------------------------------------------------

namespace {

struct Sample {
  double f;  // |dP| - r
  double g;  // its rate
};

Sample sampleAt(const SampledPath& own, const IntruderPrediction& b, double s) noexcept {
  Vec3 pa, va, pb, vb;
  own.at(s, pa, va);
  b.path.at(s, pb, vb);
  const TubeRadius r = tubeRadius(b.tube_params, *b.estimate, s);
  const Vec3 dp = pa - pb;
  const double d = dp.norm();
  return {d - r.r_m, (d > 0.0 ? dp.dot(va - vb) / d : 0.0) - r.rate_mps};
}

Sample sampleNode(const SampledPath& own, const IntruderPrediction& b, std::size_t k) noexcept {
  const Vec3 dp = own.position(k) - b.path.position(k);
  const double d = dp.norm();
  return {d - b.tube[k].r_m, (d > 0.0 ? dp.dot(own.velocity(k) - b.path.velocity(k)) / d : 0.0) - b.tube[k].rate_mps};
}

}  // namespace

Clearance clearance(const SampledPath& own, const IntruderPrediction& b, double s_from) noexcept {
  const std::size_t n = std::min(own.nodes(), b.path.nodes());
  Clearance best;
  if (n == 0) return best;
  const double ds = own.ds();
  std::size_t k0 = 0;
  Sample prev{};
  double s_prev = 0.0;
  if (s_from > 0.0) {
    k0 = std::min(static_cast<std::size_t>(std::ceil(s_from / ds - 1e-12)), n - 1);
    s_prev = std::min(s_from, static_cast<double>(n - 1) * ds);
    prev = sampleAt(own, b, s_prev);
    best = {prev.f, s_prev};
    if (static_cast<double>(k0) * ds <= s_prev) ++k0;  // s_from is a node: it has been taken
  } else {
    prev = sampleNode(own, b, 0);
    best = {prev.f, 0.0};
    k0 = 1;
  }
  for (std::size_t k = k0; k < n; ++k) {
    const double s = static_cast<double>(k) * ds;
    const Sample cur = sampleNode(own, b, k);
    if (cur.f < best.value_m) best = {cur.f, s};
    if (prev.g < 0.0 && cur.g > 0.0) {
      // A local minimum inside (s_prev, s): Illinois on the rate.
      double u0 = s_prev, u1 = s, g0 = prev.g, g1 = cur.g;
      int side = 0;
      for (int it = 0; it < kMaxRootIterations && u1 - u0 > kClearanceTimeTolerance; ++it) {
        double u = (u0 * g1 - u1 * g0) / (g1 - g0);
        if (!(u > u0 && u < u1)) u = 0.5 * (u0 + u1);
        const Sample x = sampleAt(own, b, u);
        if (x.f < best.value_m) best = {x.f, u};
        if (x.g < 0.0) {
          u0 = u;
          g0 = x.g;
          if (side == -1) g1 *= 0.5;
          side = -1;
        } else if (x.g > 0.0) {
          u1 = u;
          g1 = x.g;
          if (side == 1) g0 *= 0.5;
          side = 1;
        } else {
          break;
        }
      }
    }
    prev = cur;
    s_prev = s;
  }
  return best;
}

// ---- the ownship in the head --------------------------------------------------------------------------------------

OwnshipKinematics kinematicsOf(const Vec3& position_m, const Vec3& velocity_mps, double bank_rad) noexcept {
  OwnshipKinematics k;
  k.position_m = position_m;
  k.speed_mps = velocity_mps.norm();
  k.heading_rad = headingOf(velocity_mps);
  k.elevation_rad = elevationOf(velocity_mps);
  k.bank_rad = bank_rad;
  return k;
}

OwnshipKinematics OwnshipPredictor::step(const OwnshipKinematics& s0, const HoldCommand& c) const noexcept {
  // The commands of model::FixedWing::setCommand.
  const model::FixedWingLimits& lim = limits_;
  const double t = t_sam_s_;
  const double v_h = s0.speed_mps * std::cos(s0.elevation_rad);
  const double turn = std::clamp(wrapAngle(c.heading_rad - s0.heading_rad) / t, -lim.turn_rate_max_rad_s, lim.turn_rate_max_rad_s);
  const double theta_c = std::clamp(c.elevation_rad, -lim.dive_max_rad, lim.climb_max_rad);
  const double speed_c = std::clamp(c.speed_mps, lim.speed_min_mps, lim.speed_max_mps);
  const double speed_end = std::clamp(speed_c, s0.speed_mps - lim.acceleration_max_mps2 * t,
                                      s0.speed_mps + lim.acceleration_max_mps2 * t);
  const double v_h_min = std::min(s0.speed_mps, speed_end) * std::min(std::cos(s0.elevation_rad), std::cos(theta_c));
  const double bank_max = std::min(lim.bank_max_rad, std::atan(lim.turn_rate_max_rad_s * v_h_min / kGravity));
  const double bank_c = std::clamp(std::atan(turn * v_h / kGravity), -bank_max, bank_max);
  const double theta_rate = std::clamp((theta_c - s0.elevation_rad) / t, -lim.elevation_rate_max_rad_s, lim.elevation_rate_max_rad_s);
  const double speed_rate = std::clamp((speed_c - s0.speed_mps) / t, -lim.acceleration_max_mps2, lim.acceleration_max_mps2);

  // Two sub-steps; each moves along the exact chord of its mid-point turn rate, speed and elevation.
  OwnshipKinematics s = s0;
  const double h = 0.5 * t;
  double theta_lag = s0.elevation_rad;  // integrated only with an elevation lag
  for (int j = 0; j < 2; ++j) {
    const double mid = (j + 0.5) * h;
    const double speed = towards(s0.speed_mps, speed_c, speed_rate, mid);
    double theta;
    if (lim.t_theta_s > 0.0) {
      const double rate = std::clamp((theta_c - theta_lag) / lim.t_theta_s, -lim.elevation_rate_max_rad_s,
                                     lim.elevation_rate_max_rad_s);
      theta = theta_lag + 0.5 * h * rate;
      const double rate_mid = std::clamp((theta_c - theta) / lim.t_theta_s, -lim.elevation_rate_max_rad_s,
                                         lim.elevation_rate_max_rad_s);
      theta_lag += h * rate_mid;
    } else {
      theta = towards(s0.elevation_rad, theta_c, theta_rate, mid);
    }
    const double bank = lim.t_phi_s > 0.0 ? bank_c + (s0.bank_rad - bank_c) * std::exp(-mid / lim.t_phi_s) : bank_c;
    const double vh = speed * std::cos(theta);
    const double w = kGravity * std::tan(bank) / vh;
    const double half = 0.5 * w * h;
    const double chord = vh * h * sinc(half);
    const double heading_mid = s.heading_rad + half;
    s.position_m += Vec3(chord * std::cos(heading_mid), chord * std::sin(heading_mid), speed * std::sin(theta) * h);
    s.heading_rad = wrapAngle(s.heading_rad + w * h);
  }
  s.speed_mps = towards(s0.speed_mps, speed_c, speed_rate, t);
  s.elevation_rad = lim.t_theta_s > 0.0 ? theta_lag : towards(s0.elevation_rad, theta_c, theta_rate, t);
  s.bank_rad = lim.t_phi_s > 0.0 ? bank_c + (s0.bank_rad - bank_c) * std::exp(-t / lim.t_phi_s) : bank_c;
  return s;
}

void OwnshipPredictor::hold(const OwnshipKinematics& start, const HoldCommand& c, std::size_t nodes,
                            SampledPath& out) const noexcept {
  out.resize(nodes);
  if (nodes == 0) return;
  OwnshipKinematics s = start;
  out.position(0) = s.position_m;
  out.velocity(0) = velocityFrom(s.speed_mps, s.heading_rad, s.elevation_rad);
  const double theta_c = std::clamp(c.elevation_rad, -limits_.dive_max_rad, limits_.climb_max_rad);
  const double speed_c = std::clamp(c.speed_mps, limits_.speed_min_mps, limits_.speed_max_mps);
  for (std::size_t k = 1; k < nodes; ++k) {
    s = step(s, c);
    out.position(k) = s.position_m;
    out.velocity(k) = velocityFrom(s.speed_mps, s.heading_rad, s.elevation_rad);
    const bool steady = std::abs(wrapAngle(c.heading_rad - s.heading_rad)) < kReachedHeadingRad &&
                        s.elevation_rad == theta_c && s.speed_mps == speed_c &&
                        (limits_.t_phi_s == 0.0 || std::abs(s.bank_rad) < kReachedHeadingRad);
    if (steady) {
      // The rest is a straight line.
      const Vec3 v = out.velocity(k);
      for (std::size_t j = k + 1; j < nodes; ++j) {
        out.position(j) = out.position(k) + v * (static_cast<double>(j - k) * t_sam_s_);
        out.velocity(j) = v;
      }
      return;
    }
  }
}

void OwnshipPredictor::track(const OwnshipKinematics& start, const core::PlannedPath& plan, double plan_t_s,
                             double lookahead_s, std::size_t nodes, SampledPath& out) const noexcept {
  out.resize(nodes);
  if (nodes == 0) return;
  OwnshipKinematics s = start;
  out.position(0) = s.position_m;
  out.velocity(0) = velocityFrom(s.speed_mps, s.heading_rad, s.elevation_rad);
  for (std::size_t k = 1; k < nodes; ++k) {
    const double tau = plan_t_s + static_cast<double>(k - 1) * t_sam_s_;
    const Vec3 d = plan.returnVelocity(tau, t_sam_s_, s.position_m, 1.0 / lookahead_s);
    s = step(s, {headingOf(d), elevationOf(d), plan.speed()});
    out.position(k) = s.position_m;
    out.velocity(k) = velocityFrom(s.speed_mps, s.heading_rad, s.elevation_rad);
    const core::PlanSample here = plan.at(tau + t_sam_s_);
    const bool on_plan = (here.position_m - s.position_m).norm() < kOnPlanM &&
                         std::abs(wrapAngle(here.heading_rad - s.heading_rad)) < kOnPlanRad &&
                         std::abs(here.elevation_rad - s.elevation_rad) < kOnPlanRad;
    if (on_plan) {
      // Converged: the rest is the plan.
      for (std::size_t j = k + 1; j < nodes; ++j) {
        const core::PlanSample p = plan.at(plan_t_s + static_cast<double>(j) * t_sam_s_);
        out.position(j) = p.position_m;
        out.velocity(j) = p.velocity_mps;
      }
      return;
    }
  }
}

}  // namespace deconflict::robust
