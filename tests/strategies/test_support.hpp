#pragma once
// Shared builders for the strategy tests: a context with room for a few intruders and a straight plan.
#include <deconflict/strategies/baselines.hpp>
#include <deconflict/strategies/es.hpp>
#include <deconflict/model/intruder_motion.hpp>
#include <deconflict/strategies/registry.hpp>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace deconflict::strategies::testing {

inline StrategyContext context(const Vec3& p0 = Vec3::Zero(), const Vec3& v0 = Vec3(51.5, 0.0, 0.0),
                               std::size_t max_intruders = 3, double heading_rate = 0.0) {
  StrategyContext c;
  c.plan = core::PlannedPath(p0, v0, heading_rate);
  c.guidance.avoidance.r_safe_m = 556.0;
  c.guidance.avoidance.c_r = 0.01;
  c.guidance.t_sam_s = 1.0;
  c.max_intruders = max_intruders;
  return c;
}

inline core::StrategyInput input(double t, const Vec3& p, const Vec3& v, std::span<const core::IntruderState> b) {
  core::StrategyInput in;
  in.t_s = t;
  in.own.position_m = p;
  in.own.velocity_mps = v;
  in.intruders = b;
  return in;
}

// The message of the std::invalid_argument `f` throws, "" when it throws none (so that an expected message fails);
// any other exception passes through and fails the test.
template <class F>
std::string invalidArgumentMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

inline bool finite(const core::StrategyOutput& o) {
  return std::isfinite(o.heading_rad) && std::isfinite(o.elevation_rad) && std::isfinite(o.speed_mps);
}

// Random states of general 3-D geometry: an ownship at the origin (40-60 m/s, any heading, elevation within
// 5 deg) and 1-3 intruders 1.5-4 km away on courses towards its path ahead (a miss of up to 300 m at 20-50 s), each
// straight, turning (up to 5 deg/s) or accelerating (up to 1 m/s^2). The strategy sees three reports of them (at
// t = 0, 1, 2 s, the ownship flying straight), so every motion is identified when it decides at t = 2 s. `scale`
// stretches the ranges and the times to closest approach alike (the speeds kept; 1: the states above), for volumes
// larger than the sphere.
struct RandomState {
  StrategyContext context;
  std::vector<std::vector<core::IntruderState>> reports;  // per time
  std::vector<core::StrategyInput> inputs;
};

inline RandomState randomState(std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomState r;
  const double speed = 40.0 + 20.0 * u(rng);
  const Vec3 v = velocityFrom(speed, kPi * (2.0 * u(rng) - 1.0), degToRad(5.0) * (2.0 * u(rng) - 1.0));
  const int n = 1 + static_cast<int>(3.0 * u(rng));
  r.context = context(Vec3::Zero(), v, static_cast<std::size_t>(n));
  r.context.guidance.avoidance.r_safe_m = 300.0 + 300.0 * u(rng);
  r.context.guidance.avoidance.c_r = 0.03 * u(rng);
  std::vector<model::IntruderMotion> motions;
  for (int i = 0; i < n; ++i) {
    const double t_ca = (20.0 + 30.0 * u(rng)) * scale;
    const Vec3 target = v * t_ca + Vec3(300.0 * (2.0 * u(rng) - 1.0), 300.0 * (2.0 * u(rng) - 1.0), 100.0 * (2.0 * u(rng) - 1.0));
    model::IntruderMotion m;
    const double range = (1500.0 + 2500.0 * u(rng)) * scale;
    const Vec3 dir = velocityFrom(1.0, kPi * (2.0 * u(rng) - 1.0), degToRad(8.0) * (2.0 * u(rng) - 1.0));
    m.position_m = target + dir * range;
    m.velocity_mps = (target - m.position_m) / t_ca;
    const double kind = u(rng);
    if (kind < 0.33) m.heading_rate_rad_s = degToRad(5.0) * (2.0 * u(rng) - 1.0);
    else if (kind < 0.66) m.acceleration_knots_mps2 = {Vec3(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0, 0.0)};
    motions.push_back(m);
  }
  r.reports.resize(3);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < n; ++i) {
      core::IntruderState s;
      motions[static_cast<std::size_t>(i)].stateAt(k, s.position_m, s.velocity_mps);
      s.id = i;
      r.reports[static_cast<std::size_t>(k)].push_back(s);
    }
  }
  for (int k = 0; k < 3; ++k) r.inputs.push_back(input(k, v * k, v, r.reports[static_cast<std::size_t>(k)]));
  return r;
}

}  // namespace deconflict::strategies::testing
