// Bands allocate nothing once the solver is built, on the paths DO-365B's levels (the observer's no-allocation test,
// tests/strategies) do not take: the quartics (a sphere's track, DO-365 with HMD > DMOD) and the certified
// kinematic scan of every dimension (spheres, cylinders; DO-365's track and speed tails; DO-365 with a TCOA).
#include <deconflict/core/bands.hpp>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"

#include <vector>

namespace deconflict::core {
namespace {

TEST(BandsAllocation, QuarticsAndTheCertifiedScanAllocateNothing) {
  std::vector<BandsParams> sets;
  for (const VolumeKind kind : {VolumeKind::kSphere, VolumeKind::kCylinder, VolumeKind::kDo365}) {
    BandsParams p = BandsParams::fromAlerting(AlertingParams::do365b());
    for (std::size_t k = 0; k < 3; ++k) {
      WellClearVolume& w = p.levels[k].volume;
      if (kind == VolumeKind::kSphere) w = WellClearVolume::sphere(800.0 + 300.0 * static_cast<double>(k));
      if (kind == VolumeKind::kCylinder) w = WellClearVolume::cylinder(800.0 + 300.0 * static_cast<double>(k), 150.0);
      if (kind == VolumeKind::kDo365) w.hmd_m = 2.0 * w.dmod_m;
    }
    sets.push_back(p);
  }
  // DO-365 with a TCOA: the altitude's and the vertical speed's certified scans with the TCOA margin.
  BandsParams tcoa = BandsParams::fromAlerting(AlertingParams::do365b());
  for (std::size_t k = 0; k < 3; ++k) tcoa.levels[k].volume.tcoa_s = 15.0;
  sets.push_back(tcoa);
  const OwnshipState own{{0, 0, 1000}, {51.5, 0, 0}};
  const std::vector<IntruderState> traffic{{Vec3(3000, 100, 1000), Vec3(-51.5, 0, 0)},
                                           {Vec3(2000, -1500, 1000), Vec3(0, 51.5, 0)},
                                           {Vec3(-500, 2500, 1100), Vec3(10, -50, -1)}};
  std::size_t bands = 0;
  for (const BandsParams& p : sets) {
    BandsSolver solver(p, traffic.size());
    for (const Manoeuvre man : {Manoeuvre::kInstantaneous, Manoeuvre::kKinematic})
      for (const BandDimension dim : kBandDimensions) solver.compute(dim, man, own, traffic);  // warm up
    g_allocations = 0;
    g_counting = true;
    for (const Manoeuvre man : {Manoeuvre::kInstantaneous, Manoeuvre::kKinematic})
      for (const BandDimension dim : kBandDimensions) bands += solver.compute(dim, man, own, traffic).size();
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << toString(p.levels[0].volume.kind) << " tcoa " << p.levels[0].volume.tcoa_s;
  }
  EXPECT_GT(bands, 4u * 8u * 2u);  // not vacuous: conflicts split the dimensions
}

}  // namespace
}  // namespace deconflict::core
