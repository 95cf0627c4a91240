#pragma once
/// @file right_of_way.hpp
/// Right of way without talking (docs/swarm.md, "Right of way"): a deterministic rule that makes two equipped
/// aircraft choose complementary manoeuvres from what each sees of the other (its position and velocity, and its
/// number in the traffic, as a broadcast identity such as an ICAO 24-bit address would serve), never its intent.
///
/// Complementary, for two aircraft a and b: both turning right (or both left) by the same angle rotates their
/// relative velocity v_b - v_a by that angle the same way, so each one's turn adds to the other's; one turning right
/// and the other left cancels (the mirror that meets in the middle of a head-on swap). Vertically it is the other way
/// round: one climbing and the other descending add, both climbing cancel.
///
/// - `none`: each strategy chooses its sides as it always has.
/// - `rules-of-the-air` (ICAO Annex 2, 3.2.2, in the horizontal plane): the encounter is classed (classifyEncounter):
///   head-on, both turn right; converging, the one that has the other on its right gives way and turns right;
///   overtaking, the overtaking one gives way and turns right (alters heading to the right). The rules have the
///   stand-on and the overtaken aircraft keep course; an avoidance strategy cannot rely on the other giving way
///   (it may be scripted, or late), so when it does manoeuvre it too turns right, the one sense that adds to the
///   give-way aircraft's. The rules leave the vertical sense open: the `id` tie-break settles it. Degenerate
///   geometry (no horizontal speed, the same place) is open too: no horizontal preference.
/// - `id` (in the spirit of TCAS's coordination, which pairs the vertical senses): the aircraft with the lower number
///   climbs, the higher descends; the horizontal side is the strategy's own.
///
/// The rule sets a preference, the side tried first; a strategy that finds nothing clear on it still tries the other
/// (a manoeuvre that resolves beats a rule). Against a scripted intruder the rule acts the same way (an aircraft
/// cannot tell an equipped neighbour from one that will not react): that changes single-ownship flights, which is
/// why `none` stays the default where the rule does not measure better.

#include <deconflict/types.hpp>

#include <optional>
#include <string_view>

namespace deconflict::core {

enum class RightOfWay { kNone, kRulesOfTheAir, kId };
std::string_view toString(RightOfWay r) noexcept;
/// "none", "rules-of-the-air", "id"; nullopt otherwise.
std::optional<RightOfWay> parseRightOfWay(std::string_view text) noexcept;

/// How the rules of the air class an encounter, from one aircraft's view of the other.
enum class EncounterClass {
  kHeadOn,      ///< nearly reciprocal headings, the other nearly ahead
  kGiveWay,     ///< converging, the other on my right
  kStandOn,     ///< converging, the other on my left
  kOvertaking,  ///< I close on the other from within 70 deg of its tail
  kOvertaken,   ///< the other closes on me from within 70 deg of my tail
  kOpen,        ///< the rules cannot say: no horizontal speed, the same horizontal place, or the other dead ahead
};
std::string_view toString(EncounterClass c) noexcept;

/// Head-on: headings within this of reciprocal, and the other within this of my nose.
inline constexpr double kHeadOnHeadingRad = degToRad(30.0);
inline constexpr double kHeadOnBearingRad = degToRad(30.0);
/// Overtaking: from within 70 deg of the other's tail (Annex 2's "a line forming an angle of less than 70 degrees with
/// the plane of symmetry of the latter").
inline constexpr double kOvertakingSectorRad = degToRad(70.0);

/// The class of the encounter of aircraft a (position, velocity over the ground) with b, in the horizontal plane.
/// Every input answers: a non-finite one or a horizontal speed below 1 mm/s of either, or the same horizontal place,
/// is kOpen. Seen from b, the class is the partner's: head-on <-> head-on, give way <-> stand on, overtaking <->
/// overtaken (except on the sector boundaries, where a class may meet kOpen or a neighbour).
EncounterClass classifyEncounter(const Vec3& a_position_m, const Vec3& a_velocity_mps, const Vec3& b_position_m,
                                 const Vec3& b_velocity_mps) noexcept;

/// The sides a rule prefers for an avoidance of `other`: +1 left or up, -1 right or down, 0 no preference.
struct PreferredSides {
  int horizontal = 0;
  int vertical = 0;
  EncounterClass encounter = EncounterClass::kOpen;
};
/// Aircraft `own_number` (its number in the traffic) avoiding aircraft `other_number`. Numbers equal or negative (no
/// identity to tell them apart): no vertical preference. Never throws.
PreferredSides rightOfWaySides(RightOfWay rule, const Vec3& own_position_m, const Vec3& own_velocity_mps, int own_number,
                               const Vec3& other_position_m, const Vec3& other_velocity_mps, int other_number) noexcept;

/// The traffic-wide number of the aircraft that aircraft `own_number` sees under `id` (sim/traffic.hpp's "others"
/// order: a < v is seen as a, a > v as a - 1). A negative id stays as it is (no identity).
inline int trafficNumberOf(int own_number, int id) noexcept { return id < 0 ? id : (id < own_number ? id : id + 1); }

}  // namespace deconflict::core
