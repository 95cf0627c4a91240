#pragma once
/// @file volume_observer.hpp
/// Separation measured against a volume (core/well_clear.hpp) rather than a distance: the least normalised range
/// (WellClearVolume::ratio; < 1 strictly inside) of every intruder over the flight, for the scenario's well-clear
/// volume and for its NMAC cylinder. With the sphere of r_safe, SeparationObserver's continuous d_min is the figure
/// and this observer is not needed; with a cylinder or do365 a loss of separation is a least ratio below 1.
///
/// Continuous time: between two observed nodes the relative position is taken along the chord joining them (the
/// relative velocity the chord's, constant), and WellClearVolume::minimumRatio finds the least ratio along it in
/// closed form. The chord departs from the flown relative path by about |a_rel| h^2 / 8: at 1 s samples and a 3 deg/s
/// turn at 50 m/s, a third of a metre. At the first node (and after an absence) the node's true relative velocity
/// is used.
///
/// An intruder absent at a node (distance +infinity: not present) is not measured there and no chord joins across
/// its absence.

#include <deconflict/core/well_clear.hpp>
#include <deconflict/sim/engine.hpp>

#include <cstddef>
#include <vector>

namespace deconflict::sim {

class VolumeObserver final : public Observer {
 public:
  /// Buffers sized once for `intruders`. Throws PreconditionError on an invalid volume.
  VolumeObserver(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac, std::size_t intruders);
  void onNode(const NodeView& node) override;

  /// The least well-clear ratio of intruder i and when; +infinity (time 0) while never seen.
  double intruderRatio(std::size_t i) const noexcept { return well_clear_[i].ratio; }
  double intruderTRatio(std::size_t i) const noexcept { return well_clear_[i].t_s; }
  double intruderNmacRatio(std::size_t i) const noexcept { return nmac_[i].ratio; }
  /// Over the intruders: the least ratio, its time and intruder (-1 without intruders or never seen).
  double ratio() const noexcept;
  double tRatio() const noexcept;
  int ratioIntruder() const noexcept;
  double nmacRatio() const noexcept;

 private:
  struct Least {
    double ratio;
    double t_s = 0.0;
  };
  core::WellClearVolume well_clear_volume_, nmac_volume_;
  std::vector<Least> well_clear_, nmac_;
  std::vector<Vec3> previous_s_;
  std::vector<char> previous_valid_;
  double previous_t_s_ = 0.0;
};

}  // namespace deconflict::sim
