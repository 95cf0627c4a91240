// The sweep's flight of one encounter: sim::simulate under the sweep's policy, reduced to plain data.
#include <deconflict/eval/sweep.hpp>

#include <deconflict/sim/traffic.hpp>
#include <deconflict/sim/volume_observer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace deconflict::eval {

namespace {
// Records of an equipped intruder's plan: every half sample, to this far past the run's end (a strategy looks its
// plan up ahead of the aircraft: recovery and prediction horizons).
constexpr double kPlanBeyondRunS = 120.0;
// The widened limits leave this much room above what the scripted motion flies.
constexpr double kLimitMargin = 1.1;
// The widest bank, climb and dive the widened limits take (the model's own limits stay if they are wider).
constexpr double kBankCeilingRad = degToRad(80.0);
constexpr double kAngleCeilingRad = degToRad(85.0);
constexpr double kTurnRateCeilingRadS = degToRad(90.0);
}  // namespace

const char* toString(Equipage e) noexcept { return e == Equipage::kAll ? "all" : "own"; }

std::vector<sim::AircraftSpec> reciprocalIntruders(const sim::Scenario& scenario) {
  scenario.validate();
  const Vec3 wind = scenario.wind.velocity_mps;  // the constant part: plans are over the ground
  const double ds = 0.5 * scenario.t_sam_s;
  const auto nodes = static_cast<std::size_t>(std::ceil((scenario.duration_s + kPlanBeyondRunS) / ds)) + 1;
  std::vector<sim::AircraftSpec> out;
  out.reserve(scenario.intruders.size());
  for (const sim::IntruderSpec& b : scenario.intruders) {
    sim::AircraftSpec a;
    a.id = b.id;
    a.own.id = b.id;
    a.limits = scenario.limits;
    model::FixedWingLimits& lim = a.limits;
    double v_lo = std::numeric_limits<double>::infinity(), v_hi = 0.0, turn = 0.0, bank = 0.0, climb = 0.0,
           dive = 0.0, accel = 0.0;
    a.own.recorded_plan.reserve(nodes);
    for (std::size_t k = 0; k < nodes; ++k) {
      const double t = static_cast<double>(k) * ds;
      Vec3 p, v;
      b.motion.stateAt(t, p, v);
      a.own.recorded_plan.push_back({t, p + wind * t, v + wind});
      const double speed = v.norm(), horizontal = std::hypot(v.x(), v.y());
      v_lo = std::min(v_lo, speed);
      v_hi = std::max(v_hi, speed);
      const double elevation = elevationOf(v);
      climb = std::max(climb, elevation);
      dive = std::max(dive, -elevation);
      if (k > 0) {
        // Rates over the half sample: what a fixed-wing flying the records must turn and accelerate by.
        const Vec3 u = a.own.recorded_plan[k - 1].velocity_mps - wind;
        const double w = std::abs(wrapAngle(headingOf(v) - headingOf(u))) / ds;
        turn = std::max(turn, w);
        bank = std::max(bank, std::atan(w * horizontal / kGravity));
        accel = std::max(accel, std::abs(speed - u.norm()) / ds);
      }
    }
    b.motion.stateAt(0.0, a.own.position_m, a.own.velocity_mps);  // through the air at t0: the record's less the wind
    lim.speed_min_mps = std::min(lim.speed_min_mps, v_lo / kLimitMargin);
    lim.speed_max_mps = std::max(lim.speed_max_mps, v_hi * kLimitMargin);
    lim.turn_rate_max_rad_s = std::max(lim.turn_rate_max_rad_s, std::min(kTurnRateCeilingRadS, turn * kLimitMargin));
    lim.bank_max_rad = std::max(lim.bank_max_rad, std::min(kBankCeilingRad, bank * kLimitMargin));
    lim.climb_max_rad = std::max(lim.climb_max_rad, std::min(kAngleCeilingRad, climb * kLimitMargin));
    lim.dive_max_rad = std::max(lim.dive_max_rad, std::min(kAngleCeilingRad, dive * kLimitMargin));
    lim.acceleration_max_mps2 = std::max(lim.acceleration_max_mps2, accel * kLimitMargin);
    lim.validate();
    out.push_back(std::move(a));
  }
  return out;
}

sim::Scenario intruderScenario(const sim::Scenario& scenario, std::span<const sim::AircraftSpec> equipped, std::size_t i) {
  if (equipped.size() != scenario.intruders.size() || i >= equipped.size()) {
    detail::throwPrecondition("eval::intruderScenario", "intruder " + std::to_string(i) + " of " +
                                                            std::to_string(equipped.size()) + " equipped, " +
                                                            std::to_string(scenario.intruders.size()) + " in the scenario");
  }
  sim::Scenario s = scenario;
  s.ownship = equipped[i].own;
  s.limits = equipped[i].limits;
  s.intruders.clear();
  sim::IntruderSpec own;
  own.id = scenario.ownship.id;
  own.motion.position_m = scenario.ownship.position_m;
  own.motion.velocity_mps = scenario.ownship.velocity_mps;
  own.motion.heading_rate_rad_s = scenario.ownship.heading_rate_rad_s;
  s.intruders.push_back(std::move(own));
  for (std::size_t j = 0; j < scenario.intruders.size(); ++j)
    if (j != i) s.intruders.push_back(scenario.intruders[j]);
  return s;
}

ReciprocalOutcome flyReciprocal(const sim::Scenario& scenario, std::span<const sim::AircraftSpec> equipped_intruders,
                                std::span<sim::Pilot* const> pilots, const sim::IntegrationPolicy& policy,
                                const model::WindField& wind, double near_fraction) {
  const std::size_t n = scenario.intruders.size();
  if (equipped_intruders.size() != n || pilots.size() != n + 1) {
    detail::throwPrecondition("eval::flyReciprocal", std::to_string(n) + " intruders, " +
                                                         std::to_string(equipped_intruders.size()) + " equipped, " +
                                                         std::to_string(pilots.size()) + " pilots (want n + 1)");
  }
  const sim::Flight flight = scenario.flight(&wind);
  sim::RunMetrics metrics;
  sim::OwnshipObservers measured(scenario, flight, metrics);
  std::vector<sim::EquippedAircraft> aircraft(n + 1);
  aircraft[0].initial = flight.own;
  aircraft[0].limits = scenario.limits;
  aircraft[0].observers = measured.list();
  for (std::size_t i = 0; i < n; ++i) {
    const sim::AircraftSpec& a = equipped_intruders[i];
    sim::EquippedAircraft& e = aircraft[i + 1];
    e.initial.position_m = a.own.position_m;
    e.initial.speed_mps = a.own.velocity_mps.norm();
    e.initial.heading_rad = headingOf(a.own.velocity_mps);
    e.initial.elevation_rad = elevationOf(a.own.velocity_mps);
    e.limits = a.limits;
  }
  for (std::size_t v = 0; v <= n; ++v) {
    aircraft[v].pilot = pilots[v];
    aircraft[v].sensing = &scenario.sensing;
  }
  sim::Traffic traffic;
  traffic.equipped = aircraft;
  traffic.t_sam_s = scenario.t_sam_s;
  traffic.duration_s = scenario.duration_s;
  traffic.wind = &wind;
  traffic.seed = scenario.seed;
  traffic.parallel_from = std::numeric_limits<std::size_t>::max();  // a sweep's threads are over its encounters
  // The pairs against the scenario's volume as the ownship is measured (OwnshipObservers): the sphere by the
  // continuous d_min (near collisions below near_fraction r_safe), a cylinder or do365 by the volume observers' chords
  // (near collisions inside the NMAC cylinder).
  const double r_safe = scenario.guidance.avoidance.r_safe_m;
  const core::WellClearVolume volume = scenario.separationVolume();
  const bool sphere = volume.kind == core::VolumeKind::kSphere;
  sim::TrafficSeparationObserver pairs(n + 1, r_safe, r_safe);
  std::optional<sim::TrafficVolumeObserver> volumes;
  if (!sphere) volumes.emplace(volume, scenario.nmac, n + 1);
  sim::TrafficObserver* observers[] = {&pairs, volumes ? &*volumes : nullptr};
  sim::flyTraffic(traffic, policy, std::span<sim::TrafficObserver* const>(observers, sphere ? 1 : 2));
  measured.finish();

  ReciprocalOutcome out;
  out.own = outcomeOf(metrics);
  out.pairs = static_cast<std::uint32_t>((n + 1) * n / 2);
  out.losses = static_cast<std::uint32_t>(sphere ? pairs.count(sim::PairKind::kEquippedEquipped, r_safe) : volumes->losses());
  out.near_collisions = static_cast<std::uint32_t>(
      sphere ? pairs.count(sim::PairKind::kEquippedEquipped, near_fraction * r_safe) : volumes->nmacs());
  return out;
}

sim::IntegrationPolicy sweepPolicy(const sim::Scenario& scenario) {
  return sim::IntegrationPolicy::perSample(scenario.t_sam_s, scenario.limits);
}

Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot) {
  return flyEncounter(scenario, pilot, sweepPolicy(scenario));
}

Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot, const sim::IntegrationPolicy& policy) {
  scenario.validate();
  return flyEncounter(scenario, pilot, policy, scenario.windField());
}

Outcome flyEncounter(const sim::Scenario& scenario, sim::Pilot& pilot, const sim::IntegrationPolicy& policy,
                     const model::WindField& wind) {
  const std::size_t n = scenario.intruders.size();
  if (n > encounters::kMaxIntruders) {
    detail::throwPrecondition("eval::flyEncounter", "intruders = " + std::to_string(n) + " exceeds kMaxIntruders = " +
                                                        std::to_string(encounters::kMaxIntruders));
  }
  // The same flight and observers as `run`: `run --integration sweep` gives this outcome bit for bit.
  return outcomeOf(sim::simulate(scenario, pilot, nullptr, policy, wind).metrics);
}

Outcome outcomeOf(const sim::RunMetrics& m) {
  Outcome o;
  o.d_min_m = m.d_min_m;
  o.t_d_min_s = m.t_d_min_s;
  o.d_min_intruder = m.d_min_intruder;
  o.loss_of_separation = m.loss_of_separation;
  o.volume = m.volume;
  o.well_clear_ratio = m.well_clear_ratio;
  o.nmac = m.nmac;
  o.phase_at_d_min = m.phase_at_d_min;
  o.cost = m.cost;
  o.intruder_d_min_m.fill(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < m.intruder_d_min_m.size() && i < encounters::kMaxIntruders; ++i)
    o.intruder_d_min_m[i] = m.intruder_d_min_m[i];
  for (std::size_t i = 0; i < m.intruder_loss.size() && i < encounters::kMaxIntruders; ++i)
    o.intruder_loss[i] = m.intruder_loss[i] != 0;
  return o;
}

}  // namespace deconflict::eval
