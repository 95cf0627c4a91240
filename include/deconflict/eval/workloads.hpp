#pragma once
/// @file workloads.hpp
/// The swarm workloads of `deconflict swarm` (docs/swarm.md section 5): scenarios of N equipped aircraft on waypoint
/// routes, built from a few parameters, deterministic for a seed.
///   circle   N aircraft on a horizontal circle of radius R at one altitude, each to its antipode (RVO2's Circle);
///   sphere   N aircraft on a sphere of radius R about (0, 0, altitude), each to its antipode, only on the band of
///            latitudes a diameter can be flown within 0.8 of the climb and dive limits (RVO2-3D's Sphere);
///   flows    N aircraft at `density` per km^3 in a box `band` deep, each level on a random heading to where it leaves
///            the box (cut to what it can fly in the time limit);
///   corridor two opposing flows along a corridor `length` long and `width` wide, half the aircraft each way;
///   merge    `flows` streams on rays 360 / flows degrees apart converging on one waypoint at the origin, then on
///            together to a common exit `radius` beyond it.
/// The time limit (duration) is 1.3 times the longest straight-line time plus a minute unless given.

#include <deconflict/sim/scenario.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace deconflict::eval {

struct WorkloadParams {
  std::size_t agents = 16;
  std::uint64_t seed = 1;
  double speed_mps = 50.0;
  double altitude_m = 1000.0;
  double r_safe_m = 150.0;
  double radius_m = 0.0;           ///< circle, sphere, merge; 0: such that neighbours start 4 r_safe apart (>= 2 km)
  double density_per_km3 = 1.0;    ///< flows
  double band_m = 300.0;           ///< flows, corridor: the altitude band's depth
  double length_m = 20000.0;       ///< corridor
  double width_m = 1000.0;         ///< corridor
  int flows = 4;                   ///< merge
  double duration_s = 0.0;         ///< 0: the workload's own time limit
  double conflict_range_m = 3000.0;
  std::size_t max_neighbours = 16;
  /// The right-of-way rule of every aircraft's strategy (strategy_params.<strategy>.right_of_way, written into the
  /// scenario file; core/right_of_way.hpp); empty: the strategy's default.
  std::string right_of_way;
};

/// circle, sphere, flows, corridor, merge.
std::vector<std::string_view> workloadNames();

/// The workload as a scenario (its aircraft: list, traffic settings, r_safe, a 1 s t_sam). Throws
/// std::invalid_argument naming an unknown workload (and the known ones) or a bad parameter.
sim::Scenario makeWorkload(std::string_view name, const WorkloadParams& p);

}  // namespace deconflict::eval
