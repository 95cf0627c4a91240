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
///
/// VolumeChord is that measurement for one pair; VolumeObserver applies it to the ownship and each intruder,
/// TrafficVolumeObserver (traffic.hpp's events) to every pair of equipped aircraft: one code for both.

#include <deconflict/core/well_clear.hpp>
#include <deconflict/sim/engine.hpp>
#include <deconflict/sim/traffic.hpp>

#include <cstddef>
#include <limits>
#include <vector>

namespace deconflict::sim {

/// The least well-clear and NMAC ratios of one pair along the chords joining the nodes it is observed at (above).
class VolumeChord {
 public:
  struct Least {
    double ratio = std::numeric_limits<double>::infinity();  ///< +infinity (time 0) while never seen
    double t_s = 0.0;
  };
  /// The pair at a node at t_s: s = P_b - P_a, v its true relative velocity (used at a first sight);
  /// `previous_t_s` the time of the node before (a chord joins them when the pair was observed there and
  /// t_s > previous_t_s). Inputs finite (not checked: a hot path).
  void observe(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac, double t_s,
               double previous_t_s, const Vec3& s_m, const Vec3& v_mps) noexcept;
  /// Not observed at this node: no chord joins across it.
  void absent() noexcept { previous_valid_ = false; }
  const Least& wellClear() const noexcept { return well_clear_; }
  const Least& nmac() const noexcept { return nmac_; }

 private:
  Least well_clear_, nmac_;
  Vec3 previous_s_ = Vec3::Zero();
  bool previous_valid_ = false;
};

class VolumeObserver final : public Observer {
 public:
  /// Buffers sized once for `intruders`. Throws PreconditionError on an invalid volume.
  VolumeObserver(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac, std::size_t intruders);
  void onNode(const NodeView& node) override;

  /// The least well-clear ratio of intruder i and when; +infinity (time 0) while never seen.
  double intruderRatio(std::size_t i) const noexcept { return chords_[i].wellClear().ratio; }
  double intruderTRatio(std::size_t i) const noexcept { return chords_[i].wellClear().t_s; }
  double intruderNmacRatio(std::size_t i) const noexcept { return chords_[i].nmac().ratio; }
  /// Over the intruders: the least ratio, its time and intruder (-1 without intruders or never seen).
  double ratio() const noexcept;
  double tRatio() const noexcept;
  int ratioIntruder() const noexcept;
  double nmacRatio() const noexcept;

 private:
  core::WellClearVolume well_clear_volume_, nmac_volume_;
  std::vector<VolumeChord> chords_;
  double previous_t_s_ = 0.0;
};

/// Every pair of the first `equipped` (equipped) aircraft of a traffic flight measured against a volume, as
/// VolumeObserver measures the ownship and an intruder, at every observed node: a loss of separation is a least
/// well-clear ratio below 1, a near collision a least NMAC ratio below 1. O(E^2) per node and E(E-1)/2 chords of
/// memory: meant for the few aircraft of an encounter (the reciprocal sweep's), not a swarm, whose losses are
/// TrafficSeparationObserver's d_min < r_safe. Equipped aircraft are always present.
class TrafficVolumeObserver final : public TrafficObserver {
 public:
  /// Buffers sized once. Throws PreconditionError on an invalid volume, and at a node of a flight with fewer than
  /// `equipped` equipped aircraft.
  TrafficVolumeObserver(const core::WellClearVolume& well_clear, const core::WellClearVolume& nmac,
                        std::size_t equipped);
  void onTrafficNode(const TrafficNodeView& v) override;

  /// The pair a < b (< equipped).
  const VolumeChord& pair(std::size_t a, std::size_t b) const noexcept;
  /// Pairs whose least well-clear ratio fell below 1 (losses of separation), and whose least NMAC ratio did.
  std::size_t losses() const noexcept;
  std::size_t nmacs() const noexcept;

 private:
  core::WellClearVolume well_clear_volume_, nmac_volume_;
  std::size_t equipped_;
  std::vector<VolumeChord> chords_;  // pair (a, b), a < b: at a * equipped - a (a + 1) / 2 + b - a - 1
  double previous_t_s_ = 0.0;
};

}  // namespace deconflict::sim
