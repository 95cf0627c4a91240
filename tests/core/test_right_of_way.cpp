// Right of way without talking (core/right_of_way.hpp): the classification of an encounter by the rules of the air,
// seeded over thousands of geometries, and the sides each rule prefers.
#include <deconflict/core/right_of_way.hpp>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <array>

namespace deconflict::core {
namespace {

Vec3 headingVelocity(double speed, double heading_deg) {
  return {speed * std::cos(degToRad(heading_deg)), speed * std::sin(degToRad(heading_deg)), 0.0};
}

TEST(RightOfWay, NamesReadBackAndOthersAreRefused) {
  for (RightOfWay r : {RightOfWay::kNone, RightOfWay::kRulesOfTheAir, RightOfWay::kId})
    EXPECT_EQ(parseRightOfWay(toString(r)), r);
  EXPECT_EQ(parseRightOfWay("rules_of_the_air"), std::nullopt);
  EXPECT_EQ(parseRightOfWay(""), std::nullopt);
}

// The three cases of the rules, built by hand: head-on, converging (the one with the other on its right gives way),
// overtaking (the one from behind).
TEST(RightOfWay, ClassesTheRulesCasesAsTheRulesDo) {
  const Vec3 a(0, 0, 1000), east = headingVelocity(50, 0);
  // Head-on, the other dead ahead on the reciprocal heading: both see head-on.
  EXPECT_EQ(classifyEncounter(a, east, Vec3(5000, 0, 1000), headingVelocity(50, 180)), EncounterClass::kHeadOn);
  EXPECT_EQ(classifyEncounter(Vec3(5000, 0, 1000), headingVelocity(50, 180), a, east), EncounterClass::kHeadOn);
  // Converging at right angles: a flies north from the south, b west from the east; b is on a's right.
  const Vec3 pa(0, -3000, 1000), va = headingVelocity(50, 90), pb(3000, 0, 1000), vb = headingVelocity(50, 180);
  EXPECT_EQ(classifyEncounter(pa, va, pb, vb), EncounterClass::kGiveWay);
  EXPECT_EQ(classifyEncounter(pb, vb, pa, va), EncounterClass::kStandOn);
  // Overtaking: a behind b on the same heading.
  EXPECT_EQ(classifyEncounter(a, headingVelocity(60, 0), Vec3(1000, 50, 1000), east), EncounterClass::kOvertaking);
  EXPECT_EQ(classifyEncounter(Vec3(1000, 50, 1000), east, a, headingVelocity(60, 0)), EncounterClass::kOvertaken);
  // Degenerate: no horizontal speed, the same place, non-finite input.
  EXPECT_EQ(classifyEncounter(a, Vec3(0, 0, 5), Vec3(100, 0, 1000), east), EncounterClass::kOpen);
  EXPECT_EQ(classifyEncounter(a, east, Vec3(0, 0, 1200), headingVelocity(50, 180)), EncounterClass::kOpen);
  EXPECT_EQ(classifyEncounter(a, Vec3(NAN, 0, 0), Vec3(100, 0, 1000), east), EncounterClass::kOpen);
  EXPECT_EQ(classifyEncounter(a, east, Vec3(INFINITY, 0, 1000), east), EncounterClass::kOpen);
}

// 20,000 random pairs on collision courses (both reach one point at one time): the class does not depend on where
// the pair is, how it is turned or on its altitudes, and the two views are partners (head-on <-> head-on, give way
// <-> stand on, overtaking <-> overtaken) away from the sector boundaries. Off a collision course two aircraft may
// both have the other on the right (passing side by side): both give way, and both turn right all the same.
TEST(RightOfWay, TheClassIsTheGeometrysAndTheTwoViewsArePartners) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto partner = [](EncounterClass c) {
    switch (c) {
      case EncounterClass::kGiveWay: return EncounterClass::kStandOn;
      case EncounterClass::kStandOn: return EncounterClass::kGiveWay;
      case EncounterClass::kOvertaking: return EncounterClass::kOvertaken;
      case EncounterClass::kOvertaken: return EncounterClass::kOvertaking;
      default: return c;
    }
  };
  const double margin = degToRad(0.5);
  const auto nearEdge = [&](double angle) {
    for (double edge : {kHeadOnBearingRad, kPi - kHeadOnHeadingRad, kPi - kOvertakingSectorRad, 0.5 * kPi, 0.0, kPi})
      if (std::abs(std::abs(angle) - edge) < margin) return true;
    return false;
  };
  std::array<int, 6> seen{};
  for (int k = 0; k < 20000; ++k) {
    const Vec3 meet(8000 * (u(rng) - 0.5), 8000 * (u(rng) - 0.5), 300 + 1000 * u(rng));
    const double t = 20 + 60 * u(rng);
    const Vec3 va = headingVelocity(30 + 50 * u(rng), 360 * u(rng)) + Vec3(0, 0, 10 * (u(rng) - 0.5));
    const Vec3 vb = headingVelocity(30 + 50 * u(rng), 360 * u(rng)) + Vec3(0, 0, 10 * (u(rng) - 0.5));
    const Vec3 pa = meet - va * t, pb = meet - vb * t;
    const double bearing_b = wrapAngle(std::atan2(pb.y() - pa.y(), pb.x() - pa.x()) - std::atan2(va.y(), va.x()));
    const double bearing_a = wrapAngle(std::atan2(pa.y() - pb.y(), pa.x() - pb.x()) - std::atan2(vb.y(), vb.x()));
    const double rel = wrapAngle(std::atan2(vb.y(), vb.x()) - std::atan2(va.y(), va.x()));
    if (nearEdge(bearing_a) || nearEdge(bearing_b) || nearEdge(rel)) continue;
    const EncounterClass ab = classifyEncounter(pa, va, pb, vb);
    ++seen[static_cast<std::size_t>(ab)];
    // Turned about the vertical and moved (and shifted in altitude): the same class.
    const Eigen::AngleAxisd r(2 * kPi * u(rng), Vec3::UnitZ());
    const Vec3 shift(5000 * u(rng), -7000 * u(rng), 400 * u(rng));
    EXPECT_EQ(classifyEncounter(r * pa + shift, r * va, r * pb + shift, r * vb), ab) << k;
    EXPECT_EQ(classifyEncounter(pb, vb, pa, va), partner(ab)) << k << " " << toString(ab);
  }
  for (std::size_t c = 0; c < 5; ++c) EXPECT_GT(seen[c], 100) << toString(static_cast<EncounterClass>(c));
}

// The sides: none prefers nothing; id only the vertical (the lower number climbs); rules-of-the-air turns right in
// every class it names, and settles the vertical by id. Two aircraft always get complementary senses: the same
// horizontal (which rotates their relative velocity the same way), opposite vertical.
TEST(RightOfWay, EachRulesSidesAreComplementaryForThePair) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 5000; ++k) {
    const Vec3 pa(8000 * (u(rng) - 0.5), 8000 * (u(rng) - 0.5), 1000), pb(8000 * (u(rng) - 0.5), 8000 * (u(rng) - 0.5), 1000);
    const Vec3 va = headingVelocity(50, 360 * u(rng)), vb = headingVelocity(50, 360 * u(rng));
    const int na = static_cast<int>(u(rng) * 10), nb = na + 1 + static_cast<int>(u(rng) * 10);
    const PreferredSides none = rightOfWaySides(RightOfWay::kNone, pa, va, na, pb, vb, nb);
    EXPECT_EQ(none.horizontal, 0);
    EXPECT_EQ(none.vertical, 0);
    const PreferredSides ia = rightOfWaySides(RightOfWay::kId, pa, va, na, pb, vb, nb);
    const PreferredSides ib = rightOfWaySides(RightOfWay::kId, pb, vb, nb, pa, va, na);
    EXPECT_EQ(ia.horizontal, 0);
    EXPECT_EQ(ia.vertical, 1);
    EXPECT_EQ(ib.vertical, -1);
    const PreferredSides ra = rightOfWaySides(RightOfWay::kRulesOfTheAir, pa, va, na, pb, vb, nb);
    const PreferredSides rb = rightOfWaySides(RightOfWay::kRulesOfTheAir, pb, vb, nb, pa, va, na);
    EXPECT_EQ(ra.encounter, classifyEncounter(pa, va, pb, vb));
    EXPECT_EQ(ra.horizontal, ra.encounter == EncounterClass::kOpen ? 0 : -1);
    if (ra.encounter != EncounterClass::kOpen && rb.encounter != EncounterClass::kOpen) {
      EXPECT_EQ(ra.horizontal, rb.horizontal);
    }
    EXPECT_EQ(ra.vertical, -rb.vertical);
  }
  // No identity (equal or negative numbers): no vertical preference.
  const Vec3 p(0, 0, 1000), v = headingVelocity(50, 0);
  EXPECT_EQ(rightOfWaySides(RightOfWay::kId, p, v, 3, Vec3(4000, 0, 1000), -v, 3).vertical, 0);
  EXPECT_EQ(rightOfWaySides(RightOfWay::kId, p, v, 0, Vec3(4000, 0, 1000), -v, -1).vertical, 0);
}

TEST(RightOfWay, TrafficNumbersFromTheOthersOrder) {
  // Aircraft 2 sees 0, 1 as 0, 1 and 3, 4 as 2, 3.
  EXPECT_EQ(trafficNumberOf(2, 0), 0);
  EXPECT_EQ(trafficNumberOf(2, 1), 1);
  EXPECT_EQ(trafficNumberOf(2, 2), 3);
  EXPECT_EQ(trafficNumberOf(2, 3), 4);
  EXPECT_EQ(trafficNumberOf(0, 0), 1);  // the single ownship's intruder 0 is aircraft 1
  EXPECT_EQ(trafficNumberOf(2, -1), -1);
}

}  // namespace
}  // namespace deconflict::core
