// control::Goal survives the trip through the IDL GoalSpec union unchanged, for every kind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sleigh/wire/goal_wire.h"

namespace sleigh::wire {
namespace {

control::Goal RoundTrip(const control::Goal& goal) {
  WireGoal w;
  ToWire(goal, &w);
  return FromWire(w.spec);
}

TEST(GoalWire, EveryKindRoundTrips) {
  EXPECT_TRUE(std::holds_alternative<control::NoGoal>(RoundTrip(control::NoGoal{})));

  control::PeriodicGoal periodic{{2.0, 1.5, 0.1, 0.3, control::Wave::kCos}};
  const auto p = std::get<control::PeriodicGoal>(RoundTrip(periodic)).torque;
  EXPECT_EQ(p.A, 2.0);
  EXPECT_EQ(p.Omega, 1.5);
  EXPECT_EQ(p.tau0, 0.1);
  EXPECT_EQ(p.phi, 0.3);
  EXPECT_EQ(p.wave, control::Wave::kCos);

  control::SpeedHeadingGoal speed;
  speed.speed = 0.4;
  speed.law = control::HeadingLaw::kIntegral;
  const auto s = std::get<control::SpeedHeadingGoal>(RoundTrip(speed));
  EXPECT_EQ(s.speed, 0.4);
  EXPECT_FALSE(control::IsSet(s.heading));
  EXPECT_FALSE(control::IsSet(s.gain));
  EXPECT_EQ(s.law, control::HeadingLaw::kIntegral);
  speed.heading = 1.2;
  speed.gain = -2.0;
  const auto s2 = std::get<control::SpeedHeadingGoal>(RoundTrip(speed));
  EXPECT_EQ(s2.heading, 1.2);
  EXPECT_EQ(s2.gain, -2.0);

  control::PathGoal circle;
  circle.path = control::CirclePath{1.0, 2.0, 10.0, true};
  circle.lookahead = 1.5;
  const auto c = std::get<control::PathGoal>(RoundTrip(circle));
  const auto& cp = std::get<control::CirclePath>(c.path);
  EXPECT_EQ(cp.radius, 10.0);
  EXPECT_TRUE(cp.clockwise);
  EXPECT_EQ(c.lookahead, 1.5);

  control::PathGoal waypoints;
  waypoints.path = control::WaypointPath{{{0.0, 0.0}, {5.0, 1.0}, {9.0, -3.0}}};
  waypoints.end = control::PathEnd::kHoldHeading;
  const auto w = std::get<control::PathGoal>(RoundTrip(waypoints));
  EXPECT_EQ(std::get<control::WaypointPath>(w.path).points,
            std::get<control::WaypointPath>(waypoints.path).points);
  EXPECT_EQ(w.end, control::PathEnd::kHoldHeading);

  control::PathGoal line;
  line.path = control::LinePath{1.0, -1.0, 0.5};
  EXPECT_EQ(
      std::get<control::LinePath>(std::get<control::PathGoal>(RoundTrip(line)).path).direction,
      0.5);

  control::WellGoal well;
  well.well = 0;
  well.resume.A = 50.0;
  well.Kp = 300.0;
  well.rate_tolerance = 0.2;
  const auto wg = std::get<control::WellGoal>(RoundTrip(well));
  EXPECT_EQ(wg.well, 0);
  EXPECT_EQ(wg.Kp, 300.0);
  EXPECT_TRUE(std::isnan(wg.Kd));  // unset travels as NaN: the model's default applies
  EXPECT_EQ(wg.rate_tolerance, 0.2);
  EXPECT_EQ(wg.resume.A, 50.0);
}

TEST(GoalWire, TooManyWaypointsAreRefusedBeforeSending) {
  control::PathGoal g;
  control::WaypointPath path;
  for (int i = 0; i < 1001; ++i) path.points.push_back({static_cast<double>(i), 0.0});
  g.path = path;
  WireGoal w;
  EXPECT_THROW(ToWire(g, &w), std::invalid_argument);
}

TEST(GoalWire, NamedValuesRefuseDuplicates) {
  sleigh_NamedValue v[2]{};
  std::strcpy(v[0].name, "m");
  std::strcpy(v[1].name, "m");
  sleigh_NamedValues seq{2, 2, v, false};
  // The message names the list, so a spawn with params and init says which one.
  try {
    FromWire(seq, "init");
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "init.m: given twice");
  }
  seq._length = 1;
  EXPECT_EQ(FromWire(seq, "params").at("m"), 0.0);
}

// Bounded strings are cut on a UTF-8 character boundary (a cut inside one leaves invalid text).
TEST(GoalWire, CopyBoundedCutsOnCharacterBoundaries) {
  char out[8];                         // string<7>
  CopyBounded(out, "abcdef\xc3\xa9");  // the 2-byte character would end at byte 8: left out
  EXPECT_STREQ(out, "abcdef");
  CopyBounded(out, "ab\xe2\x82\xac\xe2\x82\xac");  // "ab" + two 3-byte euro signs: one fits
  EXPECT_STREQ(out, "ab\xe2\x82\xac");
  CopyBounded(out, "\xf0\x9f\x9b\xb7\xf0\x9f\x9b\xb7");  // two 4-byte characters: one fits
  EXPECT_STREQ(out, "\xf0\x9f\x9b\xb7");
  CopyBounded(out, "1234567890");  // ASCII: the first 7
  EXPECT_STREQ(out, "1234567");
  CopyBounded(out, "short");
  EXPECT_STREQ(out, "short");
}

}  // namespace
}  // namespace sleigh::wire
