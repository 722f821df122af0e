// The goal grammar shared by sleigh-analyze track and sleighctl goal.
#include <gtest/gtest.h>

#include "sleigh/control/goal_grammar.h"

namespace sleigh {
namespace {

using control::ParseGoal;
using UsageError = control::GoalSyntaxError;

// Issue 11, cosmetic: 4.9e-324 (a denormal, strtod's ERANGE underflow) was "not a number"; an
// overflow is "out of range", and neither is called not a number.
TEST(GoalGrammar, TinyNumbersAreNumbersAndHugeOnesOutOfRange) {
  EXPECT_EQ(std::get<control::PeriodicGoal>(ParseGoal("periodic:A=4.9e-324,Omega=1")).torque.A,
            4.9e-324);
  try {
    ParseGoal("periodic:A=1e999,Omega=1");
    FAIL() << "expected a GoalSyntaxError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'1e999' is out of range"), std::string::npos) << e.what();
  }
}

TEST(GoalGrammar, ParsesEveryKind) {
  EXPECT_TRUE(std::holds_alternative<control::NoGoal>(ParseGoal("none")));
  const auto periodic =
      std::get<control::PeriodicGoal>(ParseGoal("periodic:A=2,Omega=1.5,phase=cos"));
  EXPECT_EQ(periodic.torque.A, 2.0);
  EXPECT_EQ(periodic.torque.Omega, 1.5);
  EXPECT_EQ(periodic.torque.wave, control::Wave::kCos);

  const auto speed =
      std::get<control::SpeedHeadingGoal>(ParseGoal("speed:v=0.2,heading=1.57,law=integral"));
  EXPECT_EQ(speed.speed, 0.2);
  EXPECT_EQ(speed.heading, 1.57);
  EXPECT_EQ(speed.law, control::HeadingLaw::kIntegral);
  EXPECT_FALSE(
      control::IsSet(std::get<control::SpeedHeadingGoal>(ParseGoal("speed:v=0.3")).heading));

  const auto line = std::get<control::PathGoal>(ParseGoal("path:line:3,0,1.5708,v=0.2,L=2"));
  EXPECT_EQ(std::get<control::LinePath>(line.path).x0, 3.0);
  EXPECT_EQ(line.lookahead, 2.0);
  const auto circle = std::get<control::PathGoal>(ParseGoal("path:circle:0,0,10"));
  EXPECT_EQ(std::get<control::CirclePath>(circle.path).radius, 10.0);
  EXPECT_EQ(circle.lookahead, 1.5);  // Fig. 4.2's look-ahead for the circle
  const auto way =
      std::get<control::PathGoal>(ParseGoal("path:waypoints:0,0;5,0;5,5,v=0.3,end=hold"));
  EXPECT_EQ(std::get<control::WaypointPath>(way.path).points.size(), 3u);
  EXPECT_EQ(way.speed, 0.3);
  EXPECT_EQ(way.end, control::PathEnd::kHoldHeading);

  const auto well = std::get<control::WellGoal>(ParseGoal("well:to=0,Kp=400,Kd=400,A=100,Omega=1"));
  EXPECT_EQ(well.well, 0);
  EXPECT_EQ(well.resume.A, 100.0);
}

TEST(GoalGrammar, RejectsBadGoalsWithMessages) {
  for (const char* bad : {"speed:v=-0.2", "speed:heading=1", "speed:v=nan", "path:circle:0,0,0",
                          "path:circle:0,0,-3", "path:waypoints:", "path:waypoints:1,1",
                          "path:waypoints:0,0;0,0", "path:line:0,0", "path:spiral:1", "well:to=2",
                          "well:Kp=1", "teleport", "periodic:Omega=-1", "speed:v=0.2,frob=1"}) {
    EXPECT_THROW(ParseGoal(bad), UsageError) << bad;
  }
  try {  // messages carry the caller's option or config field, not another option's name
    ParseGoal("periodic:A=x", "fleet[0].goal");
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fleet[0].goal A:", 0), 0u) << e.what();
  }
  try {
    ParseGoal("path:circle:0,0,-3");
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sleigh
