// The best-effort search and the pull-back to the tangency (core/best_effort.hpp).
#include "best_effort.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace deconflict::core::internal {

namespace {

// A coarse grid, then a pattern search around its best point down to the tolerance.
constexpr double kBestEffortHeadingStep_rad = degToRad(10.0);
constexpr double kBestEffortElevationStep_rad = degToRad(5.0);
constexpr double kBestEffortRefineTolerance_rad = degToRad(0.05);
// Scan step along the path from the current angles to a clear grid point, as a fraction of the path.
constexpr double kPathScanStep = 0.02;

// The joint margin along the straight path s in [0, 1] from the angles (gamma0, theta_start) to
// (gamma0 + d_gamma, theta_start + d_theta), with its derivatives in s and a safe step.
struct AnglePath {
  const Constrained& c;
  double theta_start;
  double d_gamma;
  double d_theta;
  double inv_rate;  // 1 / bound of |dV_a / ds|, 0 for a path of zero length

  RootScanSample operator()(double s) const noexcept {
    const double speed = c.speed;
    const double g = c.gamma0 + s * d_gamma;
    const double th = theta_start + s * d_theta;
    const double cg = std::cos(g), sg = std::sin(g), ct = std::cos(th), st = std::sin(th);
    const Vec3 dv = speed * (d_gamma * Vec3(-ct * sg, ct * cg, 0.0) + d_theta * Vec3(-st * cg, -st * sg, ct));
    const Vec3 ddv = speed * (d_gamma * d_gamma * Vec3(-ct * cg, -ct * sg, 0.0) +
                              2.0 * d_gamma * d_theta * Vec3(st * sg, -st * cg, 0.0) +
                              d_theta * d_theta * Vec3(-ct * cg, -ct * sg, -st));
    return c.evaluate(Vec3(speed * ct * cg, speed * ct * sg, speed * st), inv_rate, dv, ddv);
  }
};

}  // namespace

Candidate bestEffort(const Constrained& c, const AvoidanceParams& p) noexcept {
  const double speed = c.speed;
  const double gamma0 = c.gamma0;
  const double theta_now = c.theta0;
  const double theta0 = std::clamp(theta_now, -p.dive_max_rad, p.climb_max_rad);
  const bool turn = p.mode != ModePolicy::kVertical;
  const bool climb = p.mode != ModePolicy::kHorizontal;
  const int heading_steps = turn ? static_cast<int>(std::ceil(kPi / kBestEffortHeadingStep_rad)) : 0;
  const int up_steps = climb ? static_cast<int>(std::ceil((p.climb_max_rad - theta0) / kBestEffortElevationStep_rad)) : 0;
  const int down_steps = climb ? static_cast<int>(std::ceil((theta0 + p.dive_max_rad) / kBestEffortElevationStep_rad)) : 0;
  Candidate out{.heading_rad = gamma0, .elevation_rad = climb ? theta0 : theta_now};
  double best = -1.0;
  // The elevations of the grid and their sines and cosines, once (the limits are below pi/2, so at most
  // 2 * 90 / 5 + 1 rows; no allocation).
  constexpr int kMaxRows = static_cast<int>(kPi / kBestEffortElevationStep_rad) + 3;
  std::array<double, kMaxRows> thetas{}, cos_t{}, sin_t{};
  const int rows = std::min(kMaxRows, up_steps + down_steps + 1);
  for (int v = 0; v < rows; ++v) {
    double theta = theta_now;
    if (climb) {
      theta = v <= up_steps ? std::min(p.climb_max_rad, theta0 + v * kBestEffortElevationStep_rad)
                            : std::max(-p.dive_max_rad, theta0 - (v - up_steps) * kBestEffortElevationStep_rad);
    }
    thetas[static_cast<std::size_t>(v)] = theta;
    cos_t[static_cast<std::size_t>(v)] = speed * std::cos(theta);
    sin_t[static_cast<std::size_t>(v)] = speed * std::sin(theta);
  }
  // Headings 0, +1, -1, +2, -2, ... steps from the current one (nearer first, so ties keep the smaller turn);
  // the last step is +pi only, the same heading as -pi.
  for (int h = 0; h <= 2 * heading_steps - 1 || h == 0; ++h) {
    const int k = h % 2 == 1 ? (h + 1) / 2 : -(h / 2);
    const double gamma = gamma0 + k * kBestEffortHeadingStep_rad;
    const double cg = std::cos(gamma);
    const double sg = std::sin(gamma);
    for (int v = 0; v < rows; ++v) {
      const auto r = static_cast<std::size_t>(v);
      const double theta = thetas[r];
      const double miss = c.minMiss(Vec3(cos_t[r] * cg, cos_t[r] * sg, sin_t[r]), best);
      if (miss > best) {
        best = miss;
        out.heading_rad = wrapAngle(gamma);
        out.elevation_rad = theta;
      }
    }
  }
  // Refine around the best grid point: a pattern search with halving steps (deterministic, a few dozen
  // evaluations), inside the elevation limits.
  double step_h = turn ? kBestEffortHeadingStep_rad / 2.0 : 0.0;
  double step_v = climb ? kBestEffortElevationStep_rad / 2.0 : 0.0;
  while (std::max(step_h, step_v) > kBestEffortRefineTolerance_rad) {
    bool moved = false;
    // The poll's three headings and three elevations about the current point, with their trigonometry,
    // computed again whenever the point moves.
    std::array<double, 3> g{}, cg{}, sg{}, th{}, ct{}, st{};
    const auto centre = [&] {
      for (std::size_t k = 0; k < 3; ++k) {
        const double step = static_cast<double>(k) - 1.0;
        g[k] = out.heading_rad + step * step_h;
        th[k] = climb ? std::clamp(out.elevation_rad + step * step_v, -p.dive_max_rad, p.climb_max_rad) : out.elevation_rad;
        cg[k] = std::cos(g[k]);
        sg[k] = std::sin(g[k]);
        ct[k] = speed * std::cos(th[k]);
        st[k] = speed * std::sin(th[k]);
      }
    };
    centre();
    for (int dh = -1; dh <= 1; ++dh) {
      for (int dv = -1; dv <= 1; ++dv) {
        if ((dh == 0 && dv == 0) || (dh != 0 && !turn) || (dv != 0 && !climb)) continue;
        const auto h = static_cast<std::size_t>(dh + 1);
        const auto v = static_cast<std::size_t>(dv + 1);
        const double miss = c.minMiss(Vec3(ct[v] * cg[h], ct[v] * sg[h], st[v]), best);
        if (miss > best) {
          best = miss;
          out.heading_rad = wrapAngle(g[h]);
          out.elevation_rad = th[v];
          moved = true;
          centre();
        }
      }
    }
    if (!moved) {
      step_h /= 2.0;
      step_v /= 2.0;
    }
  }
  out.side_h = signOf(wrapAngle(out.heading_rad - gamma0));
  out.side_v = signOf(out.elevation_rad - theta_now);
  out.velocity_mps = velocityFrom(speed, out.heading_rad, out.elevation_rad);
  return out;
}

Candidate pullBackToTangency(const Constrained& c, const AvoidanceParams& p, const Candidate& clear) noexcept {
  const double theta_start = std::clamp(c.theta0, -p.dive_max_rad, p.climb_max_rad);
  const double d_gamma = wrapAngle(clear.heading_rad - c.gamma0);
  const double d_theta = clear.elevation_rad - theta_start;
  const double rate = c.speed * std::hypot(d_gamma, d_theta);  // bounds |dV_a / ds|
  const AnglePath path{
      .c = c, .theta_start = theta_start, .d_gamma = d_gamma, .d_theta = d_theta, .inv_rate = rate > 0.0 ? 1.0 / rate : 0.0};
  const RootScanSample e0 = path(0.0);
  // Already clear at the start of the path (its elevation clamped into the limits); else the clear end when the
  // scan steps over every crossing.
  const double s = e0.value <= 0.0 ? 0.0 : scanForRoot(path, 0.0, e0, 1, 1.0, kPathScanStep, kTangencyScan).value_or(1.0);
  Candidate out = clear;
  out.feasible = true;
  out.heading_rad = wrapAngle(c.gamma0 + s * d_gamma);
  out.elevation_rad = theta_start + s * d_theta;
  out.side_h = signOf(wrapAngle(out.heading_rad - c.gamma0));
  out.side_v = signOf(out.elevation_rad - c.theta0);
  out.velocity_mps = velocityFrom(c.speed, out.heading_rad, out.elevation_rad);
  return out;
}

}  // namespace deconflict::core::internal
