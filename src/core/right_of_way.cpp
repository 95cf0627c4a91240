// Right of way without talking (include/deconflict/core/right_of_way.hpp): the one classification of an encounter by
// the rules of the air, and the sides each rule prefers.
#include <deconflict/core/right_of_way.hpp>

#include <cmath>

namespace deconflict::core {

namespace {
constexpr double kTinySpeed = 1e-3;     // m/s: below this an aircraft has no horizontal heading
constexpr double kTinyDistance = 1e-6;  // m: the same horizontal place
}  // namespace

std::string_view toString(RightOfWay r) noexcept {
  switch (r) {
    case RightOfWay::kNone: return "none";
    case RightOfWay::kRulesOfTheAir: return "rules-of-the-air";
    case RightOfWay::kId: return "id";
  }
  return "?";
}

std::optional<RightOfWay> parseRightOfWay(std::string_view text) noexcept {
  for (RightOfWay r : {RightOfWay::kNone, RightOfWay::kRulesOfTheAir, RightOfWay::kId})
    if (toString(r) == text) return r;
  return std::nullopt;
}

std::string_view toString(EncounterClass c) noexcept {
  switch (c) {
    case EncounterClass::kHeadOn: return "head-on";
    case EncounterClass::kGiveWay: return "give-way";
    case EncounterClass::kStandOn: return "stand-on";
    case EncounterClass::kOvertaking: return "overtaking";
    case EncounterClass::kOvertaken: return "overtaken";
    case EncounterClass::kOpen: return "open";
  }
  return "?";
}

EncounterClass classifyEncounter(const Vec3& pa, const Vec3& va, const Vec3& pb, const Vec3& vb) noexcept {
  if (!(pa.allFinite() && va.allFinite() && pb.allFinite() && vb.allFinite())) return EncounterClass::kOpen;
  const double dx = pb.x() - pa.x(), dy = pb.y() - pa.y();
  if (std::hypot(va.x(), va.y()) < kTinySpeed || std::hypot(vb.x(), vb.y()) < kTinySpeed ||
      std::hypot(dx, dy) < kTinyDistance) {
    return EncounterClass::kOpen;
  }
  const double heading_a = std::atan2(va.y(), va.x()), heading_b = std::atan2(vb.y(), vb.x());
  const double line = std::atan2(dy, dx);  // from a to b
  // Bearings relative to each one's heading, + on the left.
  const double bearing_of_b = wrapAngle(line - heading_a);
  const double bearing_of_a = wrapAngle(line + kPi - heading_b);
  const double relative_heading = wrapAngle(heading_b - heading_a);
  if (std::abs(relative_heading) >= kPi - kHeadOnHeadingRad && std::abs(bearing_of_b) <= kHeadOnBearingRad)
    return EncounterClass::kHeadOn;
  if (std::abs(bearing_of_a) >= kPi - kOvertakingSectorRad && std::abs(bearing_of_b) < 0.5 * kPi)
    return EncounterClass::kOvertaking;  // a is behind b, b ahead of a
  if (std::abs(bearing_of_b) >= kPi - kOvertakingSectorRad && std::abs(bearing_of_a) < 0.5 * kPi)
    return EncounterClass::kOvertaken;
  if (bearing_of_b < 0.0) return EncounterClass::kGiveWay;
  if (bearing_of_b > 0.0) return EncounterClass::kStandOn;
  return EncounterClass::kOpen;  // dead ahead, not head-on: the rules do not say
}

PreferredSides rightOfWaySides(RightOfWay rule, const Vec3& own_p, const Vec3& own_v, int own_number,
                               const Vec3& other_p, const Vec3& other_v, int other_number) noexcept {
  PreferredSides s;
  if (rule == RightOfWay::kNone) return s;
  // The vertical tie-break of both rules: the lower number climbs, the higher descends.
  if (own_number >= 0 && other_number >= 0 && own_number != other_number) s.vertical = own_number < other_number ? 1 : -1;
  if (rule == RightOfWay::kId) return s;
  s.encounter = classifyEncounter(own_p, own_v, other_p, other_v);
  // Every class the rules name turns right: the give-way one by the rules, the stand-on one, when it must act, in the
  // one sense that adds to the give-way one's turn.
  if (s.encounter != EncounterClass::kOpen) s.horizontal = -1;
  return s;
}

}  // namespace deconflict::core
