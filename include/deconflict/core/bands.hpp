#pragma once
/// @file bands.hpp
/// Bands (docs/design.md section 4.12): for one decision state, which values of one manoeuvre dimension keep the
/// ownship clear of every intruder within the lookahead, and which do not, each range with a region name as
/// DAIDALUS names them.
///
/// Naming and units: s = P_b - P_a, v = V_b - V_a (well_clear.hpp). Metres, seconds, radians. Directions in the
/// project's heading convention (counter-clockwise from +x, docs/conventions.md), the circle cut at +-pi.
///
/// Dimensions (each varies one thing, the rest of the ownship's velocity kept, as DAIDALUS's bands do):
///   - horizontal direction (track) theta in [-pi, pi]: V_a = (g cos theta, g sin theta, v_z), g = |V_a,h|;
///   - horizontal speed g in [speed_min, speed_max], the track and v_z kept;
///   - vertical speed v_z in [-vertical_speed_max, vertical_speed_max], the horizontal velocity kept;
///   - altitude z in [z_a - altitude_span, z_a + altitude_span]: the horizontal velocity kept, the ownship climbs
///     or descends at vertical_rate to z and levels off there.
///
/// Manoeuvres: instantaneous (the new value at once; an altitude is flown to at vertical_rate reached at once) or
/// kinematic (the value reached at the airframe's limit: a turn at turn_rate the shorter way round, a speed change
/// at horizontal_accel, a vertical-speed change at vertical_accel, an altitude change at vertical_rate reached at
/// vertical_accel). A kinematic path is flown as chords of kinematic_step_s with exact end points, then a line; a
/// scan flies the chords its values share once.
///
/// Conflict of a value at a level: some intruder (constant velocity) enters the level's volume along the
/// ownship's path within min(level time, lookahead): WellClearVolume::entryTime, the one test alerting uses.
/// Region of a value: the highest conflicting level's (levels counted from the top: the highest is near, the one
/// below mid, the one below that far), none when no level conflicts. Recovery: when every value of a dimension is
/// near, the values whose path stays out of the recovery volume (DO-365's NMAC cylinder by default) within the
/// lookahead are recovery.
///
/// Edges: for an instantaneous manoeuvre, in closed form wherever the geometry allows: every value at which an end
/// of one of WellClearVolume::violationTimes's sets can cross another's (or 0, or the level's horizon), a set can
/// appear or vanish (a tangency), or a test switch form, solved per intruder and volume (a linear or quadratic
/// equation in the value, two angles for the track; the track against a sphere and the track and speed against a
/// DO-365 volume with hmd_m > dmod_m are quartics, their roots isolated between the critical points), and each
/// interval between two consecutive values takes its middle's region. For a kinematic manoeuvre whose tests are all
/// positional (spheres and cylinders; DO-365 with tcoa_s 0 for the vertical speed and the altitude) and a finite
/// lookahead, a certified scan: from each value it steps by the least positional margin of the path over a bound on
/// how far the path moves per unit value, so no change can be stepped over (a floor of 1e-9 next to an edge). For the
/// kinematic track and speed against DO-365 (any tcoa_s), whose tests depend on the relative velocity, the same scan
/// with the certificate of the path's tail: the full chords a cell of values shares fix their bits, and the partial
/// chord and the line after it move smoothly with the value within the cell. The altitude against DO-365 with tcoa_s
/// > 0 (no closed form), instantaneous and kinematic, takes the certified scan with a vertical margin that has the
/// TCOA's part, the kinematic vertical speed against it the tail's certificate with that margin. Elsewhere (an
/// unlimited kinematic lookahead; a certified scan past its work budget, counted by certifiedFallbacks()) each level's
/// conflict test is evaluated on a fixed scan of the dimension (step_*), the closed-form
/// values that exist seed it 1e-9 either side. Every change between two scan points is refined by bisection of the
/// exact test to edge_tolerance (1e-10 rad, m/s or m). Either way an edge is the conflict test's own boundary, not a
/// grid point; an interval of at most 4e-9 (a line exactly tangent to a threshold) is a touching point and joins its
/// neighbour. The fixed scan can miss an interval narrower than its step that no seed brackets.
/// docs/design.md section 4.12 gives the closed forms and the certificate.
///
/// Simplifications: intruders fly on at constant velocity; no wind; no sensor-uncertainty widening; DAIDALUS's
/// recovery bands search the shortest recovery time with shrinking volumes, ours use one fixed recovery volume.

#include <deconflict/core/alerting.hpp>
#include <deconflict/core/avoidance.hpp>
#include <deconflict/core/well_clear.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace deconflict::core {

enum class BandRegion : std::uint8_t { kNone, kFar, kMid, kNear, kRecovery };
std::string_view toString(BandRegion r) noexcept;

enum class BandDimension : std::uint8_t { kHorizontalDirection, kHorizontalSpeed, kVerticalSpeed, kAltitude };
std::string_view toString(BandDimension d) noexcept;
inline constexpr std::array<BandDimension, 4> kBandDimensions{BandDimension::kHorizontalDirection,
                                                             BandDimension::kHorizontalSpeed,
                                                             BandDimension::kVerticalSpeed, BandDimension::kAltitude};

enum class Manoeuvre : std::uint8_t { kInstantaneous, kKinematic };
std::string_view toString(Manoeuvre m) noexcept;

/// One range of a dimension: [lower, upper] in rad, m/s or m.
struct Band {
  double lower = 0.0;
  double upper = 0.0;
  BandRegion region = BandRegion::kNone;
  bool operator==(const Band&) const = default;
};

/// One level's conflict test: the volume, and how far ahead (min(time_s, lookahead_s); +infinity allowed).
struct BandLevel {
  WellClearVolume volume;
  double time_s = 0.0;
  bool operator==(const BandLevel&) const = default;
};

struct BandsParams {
  std::array<BandLevel, kMaxAlertLevels> levels{};
  int level_count = 0;  ///< levels[0 .. level_count): lowest (far when three) to highest (near)
  double lookahead_s = 180.0;  ///< +infinity: unlimited
  WellClearVolume recovery_volume = WellClearVolume::nmac();

  double speed_min_mps = 40.0;
  double speed_max_mps = 110.0;
  double vertical_speed_max_mps = 20.0;  ///< the vertical-speed band spans +-this
  double vertical_rate_mps = 10.0;       ///< the rate an altitude is flown to
  double altitude_span_m = 1000.0;       ///< the altitude band spans the ownship's altitude +-this

  double turn_rate_rad_s = degToRad(10.0);  ///< kinematic limits
  double horizontal_accel_mps2 = 5.0;
  double vertical_accel_mps2 = 5.0;
  double kinematic_step_s = 1.0;

  double step_direction_rad = degToRad(0.05);  ///< the scan steps
  double step_speed_mps = 0.05;
  double step_vertical_speed_mps = 0.05;
  double step_altitude_m = 1.0;
  double edge_tolerance = 1e-10;
  /// Instantaneous edges in closed form where they have one and kinematic edges by the certified scan where it
  /// applies (the default); false: every edge by the fixed scan and bisection, the numerical method both are tested
  /// against.
  bool closed_form_edges = true;

  /// The alert levels' volumes and alerting times (DO-365B's by default: preventive far, corrective mid, warning
  /// near) and their lookahead.
  static BandsParams fromAlerting(const AlertingParams& alerting);
  /// Throws PreconditionError naming the field, its value and the rule: 1..3 levels with valid volumes and times
  /// > 0 (+infinity allowed), lookahead > 0, 0 < speed_min < speed_max, the rates, spans, accelerations and steps
  /// finite and > 0, kinematic_step_s > 0, edge_tolerance in (0, smallest step).
  void validate() const;
  bool operator==(const BandsParams&) const = default;
};

/// BandsSolver's internal record of where the ownship's path starts (public only so that its implementation file can
/// name it): the velocity, its horizontal speed, heading and horizontal unit, computed once per compute().
struct BandPathStart {
  Vec3 v0 = Vec3::Zero();
  double g0 = 0.0;
  double h0 = 0.0;
  Vec3 u = Vec3::Zero();
  explicit BandPathStart(const Vec3& v) : v0(v), g0(std::hypot(v.x(), v.y())), h0(headingOf(v)), u(horizontalUnit(h0)) {}
};

/// BandsSolver's internal table (public only so that its implementation file can name it): the full chords of one direction of kinematic change (a left or right turn, a speed or vertical-speed increase or
/// decrease) for one decision state: the same for every value whose change lasts longer, so a scan flies them once.
/// After k chords: the time t[k], the position pos[k], the OR of the chords' conflict bits bits[k] (k = 0: none)
/// and, for the certified scan, the least of their positional margins per level and recovery margins[k].
struct BandChordPrefix {
  std::vector<double> t;
  std::vector<Vec3> pos;
  std::vector<std::uint8_t> bits;
  std::vector<std::array<double, kMaxAlertLevels + 1>> margins;
  void clear() noexcept {
    t.clear();
    pos.clear();
    bits.clear();
    margins.clear();
  }
};

/// The certified kinematic scan's certificate at one value (docs/design.md section 4.12): the conflict bits of the
/// value's kinematic path and, per level (then recovery), a signed margin in the dimension's unit (rad, m/s or m),
/// <= 0 exactly when the level's bit is set, that moves by at most |dx| when the value moves by dx < reach (within
/// one piece of the scan: no break of the scan lies between), so that no bit can change within |margin| of the
/// value. A bit fixed over the whole piece (set by chords every value of the piece shares) has margin -infinity and
/// reach the piece's end. radius: the least of min(|margin|, reach) over the levels, 0 when the margin and the
/// exact test disagree (round-off at a boundary).
struct BandCertificate {
  std::uint8_t mask = 0;
  double radius = 0.0;
  std::array<double, kMaxAlertLevels + 1> margin{};
  std::array<double, kMaxAlertLevels + 1> reach{};
};

/// The bands of one dimension, lowest value first, adjacent ranges of different regions, covering the dimension.
using BandList = std::span<const Band>;

/// Computes bands. Buffers sized once (for the scan and at most max_intruders intruders), so compute() allocates
/// nothing. Not thread-safe: one per thread.
class BandsSolver {
 public:
  /// Throws PreconditionError on invalid params.
  BandsSolver(const BandsParams& params, std::size_t max_intruders);

  /// The bands of one dimension for the decision state. Valid until the next call. Throws PreconditionError on
  /// non-finite input or more intruders than max_intruders.
  BandList compute(BandDimension dimension, Manoeuvre manoeuvre, const OwnshipState& own,
                   std::span<const IntruderState> intruders);

  /// The region of one value of a dimension (the test the edges are the boundary of), ignoring recovery: for the
  /// tests' brute force and for callers that ask one value. Inputs as compute().
  BandRegion regionOf(BandDimension dimension, Manoeuvre manoeuvre, const OwnshipState& own,
                      std::span<const IntruderState> intruders, double value) const;

  /// The range a dimension spans for this ownship.
  std::array<double, 2> range(BandDimension dimension, const OwnshipState& own) const noexcept;

  const BandsParams& params() const noexcept { return params_; }

  /// The certified kinematic scan's certificate at one value (for the tests of the certificate itself): nullopt
  /// where the dimension has no certified scan for these params (an unlimited lookahead; DO-365 with tcoa_s > 0 on
  /// the track or the speed). reach is clipped to the next break of the scan above the value. Inputs as compute().
  std::optional<BandCertificate> certificate(BandDimension dimension, const OwnshipState& own,
                                             std::span<const IntruderState> intruders, double value);

  /// How many of compute()'s certified scans (since construction) could not be done within the buffers and took the
  /// fixed scan instead (docs/design.md section 4.12): a diagnostic the tests hold at 0 over their seeded states.
  std::size_t certifiedFallbacks() const noexcept { return certified_fallbacks_; }

 private:
  std::uint8_t conflictMask(BandDimension dimension, Manoeuvre manoeuvre, const OwnshipState& own,
                            std::span<const IntruderState> intruders, double value, const BandPathStart& start,
                            const std::array<BandChordPrefix, 2>* prefixes) const noexcept;
  /// The conflict bits of one piece of the ownship's path (from t0 for duration at v_own from p) over `known`.
  std::uint8_t segmentBits(double t0, double duration, const Vec3& p, const Vec3& v_own,
                           std::span<const IntruderState> intruders, std::uint8_t known) const noexcept;
  void buildPrefixes(BandDimension dimension, const OwnshipState& own, const BandPathStart& start,
                     std::span<const IntruderState> intruders);
  /// The certified scan's sample (docs/design.md section 4.12): the conflict bits of one value's kinematic path
  /// and a radius (in the dimension's unit) within which no bit can change; reach not clipped to the breaks.
  BandCertificate certifiedSample(BandDimension dimension, Manoeuvre manoeuvre, const OwnshipState& own,
                                  std::span<const IntruderState> intruders, double value,
                                  const BandPathStart& start) const noexcept;
  /// The values at which the certified scan's pieces end (into breaks_, sorted, the range's ends included): where
  /// the family of paths changes and, for the scan of the path's tail (velocity-dependent tests), where the number
  /// of full chords or the horizon's place on the path changes. False when they would not fit the buffer.
  bool certifiedBreaks(BandDimension dimension, Manoeuvre manoeuvre, const OwnshipState& own,
                       std::span<const IntruderState> intruders, const BandPathStart& start);
  /// The scan points of the certified scan over the dimension's range (into points_ and masks_: only the samples
  /// either side of a change of the mask); false past the work budget or when they would not fit the buffers (the
  /// fixed scan is used then, counted in certifiedFallbacks()).
  bool certifiedScan(BandDimension dimension, Manoeuvre manoeuvre, const OwnshipState& own,
                     std::span<const IntruderState> intruders, const BandPathStart& start);

  BandsParams params_;
  std::size_t max_intruders_;
  std::array<bool, kBandDimensions.size()> closed_form_{};  ///< per dimension: instantaneous edges in closed form
  std::array<bool, kBandDimensions.size()> certified_{};    ///< per dimension: kinematic edges by the certified scan
  /// per dimension: the certificate of the path's tail (the track and the speed against DO-365: tests that depend
  /// on the relative velocity), rather than of the whole path's positional margin
  std::array<bool, kBandDimensions.size()> tail_{};
  /// per dimension: the altitude against DO-365 with a TCOA (the certified scan with the vertical margin's TCOA part,
  /// instantaneous too)
  std::array<bool, kBandDimensions.size()> vertical_tcoa_{};
  std::array<WellClearVolume, kMaxAlertLevels + 1> volumes_{};  ///< per level, then recovery
  std::array<double, kMaxAlertLevels + 1> horizons_{};      ///< per level, then recovery: min(time, lookahead)
  double longest_ = 0.0;
  std::array<int, kMaxAlertLevels + 1> horizontal_twin_{};  ///< the first volume with the same horizontal test
  std::array<BandChordPrefix, 2> prefixes_;         ///< decrease (left), increase (right)
  std::vector<double> breaks_;
  std::vector<double> points_;
  std::vector<std::uint8_t> masks_;
  std::vector<double> edges_;
  std::vector<std::uint8_t> interval_masks_;
  std::vector<Band> bands_;
  std::size_t certified_budget_ = 0;     ///< the certified scan's most samples
  std::size_t certified_fallbacks_ = 0;  ///< certifiedFallbacks()
};

}  // namespace deconflict::core
