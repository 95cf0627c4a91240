// The swarm workloads (include/deconflict/eval/workloads.hpp).
#include <deconflict/eval/workloads.hpp>

#include <deconflict/bounds.hpp>

#include <deconflict/sim/random.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace deconflict::eval {

namespace {

// The time limit: the longest straight-line time, with 30 % for manoeuvres and a minute to spare.
constexpr double kTimeFactor = 1.3;
constexpr double kTimeSlack_s = 60.0;
// Neighbours on a circle start this many r_safe apart at least (and the circle is at least 2 km across).
constexpr double kStartSpacing = 4.0;
constexpr double kMinRadius_m = 2000.0;
// A sphere's diameters are flown within this fraction of the climb and dive limits.
constexpr double kClimbFraction = 0.8;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("swarm workload: " + what);
}

// A parameter: finite, > 0 when `strictly` (else >= 0, or any sign when `signed_`), within its physical bound;
// named as WorkloadParams and Python's swarm() name it ("swarm workload: speed_mps = nan must be a finite number > 0").
void requireNumber(const char* name, double x, const Bound& bound, bool strictly, bool signed_ = false) {
  const char* rule = signed_ ? "a finite number" : strictly ? "a finite number > 0" : "a finite number >= 0";
  const bool ok = std::isfinite(x) && (signed_ || (strictly ? x > 0.0 : x >= 0.0));
  require(ok, std::string(name) + " = " + detail::shortest(x) + " must be " + rule);
  require(within(bound, x), std::string(name) + ": " + beyond(bound, std::abs(x)));
}

sim::AircraftSpec routed(std::size_t i, const Vec3& start, std::vector<Vec3> waypoints, double speed_mps,
                         double arrival_m) {
  sim::AircraftSpec a;
  a.id = "u" + std::to_string(i);
  a.own.id = a.id;
  a.own.position_m = start;
  a.own.velocity_mps = (waypoints.front() - start).normalized() * speed_mps;
  a.own.waypoints_m = std::move(waypoints);
  a.arrival_radius_m = arrival_m;
  return a;
}

double ringRadius(const WorkloadParams& p) {
  if (p.radius_m > 0.0) return p.radius_m;
  return std::max(kMinRadius_m, kStartSpacing * p.r_safe_m * static_cast<double>(p.agents) / (2.0 * kPi));
}

}  // namespace

std::vector<std::string_view> workloadNames() { return {"circle", "sphere", "flows", "corridor", "merge"}; }

sim::Scenario makeWorkload(std::string_view name, const WorkloadParams& p) {
  require(p.agents >= 2, "agents = " + std::to_string(p.agents) + " must be >= 2");
  requireNumber("speed_mps", p.speed_mps, kSpeedBound, true);
  requireNumber("altitude_m", p.altitude_m, kPositionBound, false, true);
  requireNumber("r_safe_m", p.r_safe_m, kSafetyRadiusBound, true);
  requireNumber("radius_m", p.radius_m, kPositionBound, false);
  requireNumber("density_per_km3", p.density_per_km3, kDensityBound, true);
  requireNumber("band_m", p.band_m, kPositionBound, true);
  requireNumber("length_m", p.length_m, kPositionBound, true);
  requireNumber("width_m", p.width_m, kPositionBound, false);
  requireNumber("duration_s", p.duration_s, kDurationBound, false);
  requireNumber("conflict_range_m", p.conflict_range_m, kPositionBound, false);
  sim::Scenario s;
  s.name = "swarm-" + std::string(name) + "-" + std::to_string(p.agents);
  s.t_sam_s = 1.0;
  s.dt_s = 0.5;
  s.seed = p.seed;
  s.guidance.avoidance.r_safe_m = p.r_safe_m;
  s.guidance.avoidance.c_r = 0.01;
  s.guidance.avoidance.climb_max_rad = s.limits.climb_max_rad;
  s.guidance.avoidance.dive_max_rad = s.limits.dive_max_rad;
  s.guidance.turn_rate_max_rad_s = s.limits.turn_rate_max_rad_s;
  s.guidance.t_sam_s = s.t_sam_s;
  s.traffic.conflict_range_m = p.conflict_range_m;
  s.traffic.max_neighbours = p.max_neighbours;
  const double arrival = p.r_safe_m;
  sim::CounterRng rng(p.seed, 0x5741524dULL);  // "SWARM"
  double longest_m = 0.0;
  const auto n = p.agents;

  if (name == "circle") {
    const double r = ringRadius(p);
    for (std::size_t i = 0; i < n; ++i) {
      const double b = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
      const Vec3 start(r * std::cos(b), r * std::sin(b), p.altitude_m);
      s.aircraft.push_back(routed(i, start, {Vec3(-start.x(), -start.y(), p.altitude_m)}, p.speed_mps, arrival));
    }
    longest_m = 2.0 * r;
  } else if (name == "sphere") {
    const double r = ringRadius(p);
    const double lat_max = kClimbFraction * std::min(s.limits.climb_max_rad, s.limits.dive_max_rad);
    // A Fibonacci spiral over the band |latitude| <= lat_max: even spacing, no two on one diameter.
    const double z_max = std::sin(lat_max);
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < n; ++i) {
      const double z = z_max * (1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n));
      const double rho = std::sqrt(1.0 - z * z);
      const double b = golden * static_cast<double>(i);
      const Vec3 u(rho * std::cos(b), rho * std::sin(b), z);
      const Vec3 centre(0.0, 0.0, p.altitude_m);
      s.aircraft.push_back(routed(i, centre + r * u, {centre - r * u}, p.speed_mps, arrival));
    }
    longest_m = 2.0 * r;
  } else if (name == "flows") {
    const double side = 1000.0 * std::sqrt(static_cast<double>(n) / p.density_per_km3 / (p.band_m / 1000.0));
    const double limit = p.duration_s > 0.0 ? p.duration_s : 600.0;
    const double reach = p.speed_mps * (limit - kTimeSlack_s) / kTimeFactor;
    require(reach > 0.0, "duration_s must exceed " + std::to_string(kTimeSlack_s) + " s for flows");
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 start(rng.uniform(0.0, side), rng.uniform(0.0, side), p.altitude_m + rng.uniform(0.0, p.band_m));
      const double heading = rng.uniform(-kPi, kPi);
      const Vec3 u(std::cos(heading), std::sin(heading), 0.0);
      // Where it leaves the box along its heading, or as far as it can fly in the time limit.
      double exit = reach;
      for (int axis = 0; axis < 2; ++axis) {
        if (u[axis] > 0.0) exit = std::min(exit, (side - start[axis]) / u[axis]);
        if (u[axis] < 0.0) exit = std::min(exit, -start[axis] / u[axis]);
      }
      exit = std::max(exit, 2.0 * arrival);
      s.aircraft.push_back(routed(i, start, {start + exit * u}, p.speed_mps, arrival));
    }
    longest_m = reach;
    s.duration_s = limit;
  } else if (name == "corridor") {
    for (std::size_t i = 0; i < n; ++i) {
      const bool east = i % 2 == 0;
      // Each flow starts spread over the first half of its way, laterally and vertically at random in the corridor.
      const double along = rng.uniform(0.0, 0.5 * p.length_m);
      const double y = rng.uniform(-0.5 * p.width_m, 0.5 * p.width_m);
      const double z = p.altitude_m + rng.uniform(0.0, p.band_m);
      const Vec3 start(east ? along : p.length_m - along, y, z);
      const Vec3 end(east ? p.length_m : 0.0, y, z);
      s.aircraft.push_back(routed(i, start, {end}, p.speed_mps, arrival));
    }
    longest_m = p.length_m;
  } else if (name == "merge") {
    require(p.flows >= 2, "flows = " + std::to_string(p.flows) + " must be >= 2");
    const double r = ringRadius(p);
    const double spacing = kStartSpacing * p.r_safe_m;
    const std::size_t per = (n + static_cast<std::size_t>(p.flows) - 1) / static_cast<std::size_t>(p.flows);
    const Vec3 merge(0.0, 0.0, p.altitude_m);
    const Vec3 exit(0.0, r, p.altitude_m);
    for (std::size_t i = 0; i < n; ++i) {
      const auto flow = static_cast<double>(i % static_cast<std::size_t>(p.flows));
      const double b = -kPi / 2 + 2.0 * kPi * flow / p.flows + kPi / p.flows;  // no stream starts on the exit ray
      const double d = r + spacing * static_cast<double>(i / static_cast<std::size_t>(p.flows));
      const Vec3 start(d * std::cos(b), d * std::sin(b), p.altitude_m);
      s.aircraft.push_back(routed(i, start, {merge, exit}, p.speed_mps, arrival));
    }
    longest_m = r + spacing * static_cast<double>(per) + r;
  } else {
    std::string known;
    for (std::string_view k : workloadNames()) known += (known.empty() ? "" : ", ") + std::string(k);
    throw std::invalid_argument("unknown swarm workload '" + std::string(name) + "' (known: " + known + ")");
  }
  if (name != "flows") {
    s.duration_s = p.duration_s > 0.0 ? p.duration_s : std::ceil(kTimeFactor * longest_m / p.speed_mps + kTimeSlack_s);
  }
  s.ownship = s.aircraft.front().own;
  for (sim::AircraftSpec& a : s.aircraft) a.limits = s.limits;
  s.validate();
  return s;
}

}  // namespace deconflict::eval
