// sleigh-web's commands as the page sends them: each body parses to the client call it means,
// and every value this side cannot send is refused before anything is sent, with the code the
// client library gives it. (What the server answers is the browser test's: tests/web/.)
#include "commands.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sleigh::web {
namespace {

using client::ErrorCode;

ErrorCode Refusal(const std::string& name, const std::string& body) {
  try {
    ParseCommand(name, body);
  } catch (const client::RequestError& e) {
    return e.code();
  }
  return ErrorCode::kOk;
}

TEST(WebCommands, WorldControl) {
  EXPECT_TRUE(std::get<WorldCommand>(ParseCommand("pause", "{}")).pause);
  EXPECT_FALSE(std::get<WorldCommand>(ParseCommand("resume", "")).pause);
  EXPECT_EQ(std::get<WorldCommand>(ParseCommand("pause", R"({"server":"lab"})")).server, "lab");
  EXPECT_EQ(std::get<StepCommand>(ParseCommand("step", R"({"ticks":25})")).ticks, 25u);
  EXPECT_EQ(std::get<StepCommand>(ParseCommand("step", "{}")).ticks, 1u);
  EXPECT_EQ(Refusal("step", R"({"ticks":2.5})"), ErrorCode::kBadRequest);
  EXPECT_EQ(Refusal("step", R"({"ticks":0})"), ErrorCode::kBadRequest);
  const auto rate = std::get<RateCommand>(ParseCommand("rate", R"({"rtf":5,"mode":"afap"})"));
  EXPECT_EQ(rate.rate.rtf, 5.0);
  EXPECT_EQ(rate.rate.rate_hz, 0.0);  // kept
  EXPECT_EQ(rate.rate.mode, client::TimeMode::kAsFastAsPossible);
  EXPECT_EQ(Refusal("rate", "{}"), ErrorCode::kBadRequest);
  EXPECT_EQ(Refusal("rate", R"({"mode":"warp"})"), ErrorCode::kBadRequest);
}

TEST(WebCommands, SpawnTakesTheGoalGrammarAndKeyValueLists) {
  const auto c = std::get<SpawnCommand>(ParseCommand(
      "spawn", R"({"model":"viscous","id":"v9","params":"c=1,I=2","goal":"path:circle:0,0,5"})"));
  EXPECT_EQ(c.spawn.model, "viscous");
  EXPECT_EQ(c.spawn.id, "v9");
  EXPECT_EQ(c.spawn.params.at("I"), 2.0);
  EXPECT_EQ(std::get<control::CirclePath>(std::get<control::PathGoal>(c.spawn.goal).path).radius,
            5.0);
  EXPECT_EQ(Refusal("spawn", "{}"), ErrorCode::kBadRequest);  // no model
  EXPECT_EQ(Refusal("spawn", R"({"model":"viscous","goal":"speed:v=fast"})"),
            ErrorCode::kInvalidGoal);
  EXPECT_EQ(Refusal("spawn", R"({"model":"viscous","params":"c"})"), ErrorCode::kInvalidParameter);
  EXPECT_EQ(Refusal("spawn", R"({"model":"viscous","id":")" + std::string(64, 'x') + "\"}"),
            ErrorCode::kInvalidParameter);  // the IDL's bound, as the client library checks it
}

TEST(WebCommands, AClickedWaypointGoalParses) {
  const auto c = std::get<GoalCommand>(
      ParseCommand("goal", R"({"id":"v1","goal":"path:waypoints:0,0;4,1.5;8,-2,v=0.3"})"));
  EXPECT_EQ(c.id, "v1");
  const auto& goal = std::get<control::PathGoal>(c.goal);
  EXPECT_EQ(goal.speed, 0.3);
  const auto& points = std::get<control::WaypointPath>(goal.path).points;
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[2][0], 8.0);
  EXPECT_EQ(points[2][1], -2.0);
  EXPECT_EQ(Refusal("goal", R"({"id":"v1","goal":"path:waypoints:1,1"})"),
            ErrorCode::kInvalidGoal);                                        // one point
  EXPECT_EQ(Refusal("goal", R"({"goal":"none"})"), ErrorCode::kBadRequest);  // no id
}

TEST(WebCommands, TorqueTextIsSentAsTypedSoNanReachesTheServer) {
  EXPECT_EQ(std::get<TorqueCommand>(ParseCommand("torque", R"({"id":"v1","tau":0.25})")).tau, 0.25);
  EXPECT_EQ(std::get<TorqueCommand>(ParseCommand("torque", R"({"id":"v1","tau":"-1.5"})")).tau,
            -1.5);
  EXPECT_TRUE(std::isnan(
      std::get<TorqueCommand>(ParseCommand("torque", R"({"id":"v1","tau":"nan"})")).tau));
  EXPECT_TRUE(std::isinf(
      std::get<TorqueCommand>(ParseCommand("torque", R"({"id":"v1","tau":"inf"})")).tau));
  EXPECT_EQ(Refusal("torque", R"({"id":"v1","tau":"strong"})"), ErrorCode::kInvalidTorque);
  EXPECT_EQ(Refusal("torque", R"({"id":"v1","tau":"1.5x"})"), ErrorCode::kInvalidTorque);
  EXPECT_EQ(Refusal("torque", R"({"id":"v1"})"), ErrorCode::kBadRequest);
  EXPECT_FALSE(ParseTorqueText(""));
  EXPECT_EQ(*ParseTorqueText("1e-3"), 1e-3);
}

TEST(WebCommands, MalformedBodiesAndUnknownNames) {
  EXPECT_EQ(Refusal("pause", "[1,2]"), ErrorCode::kBadRequest);
  EXPECT_EQ(Refusal("pause", "{not json"), ErrorCode::kBadRequest);
  EXPECT_EQ(Refusal("kill", R"({"id":7})"), ErrorCode::kBadRequest);
  EXPECT_EQ(Refusal("launch", R"({"id":"v1"})"), ErrorCode::kBadRequest);
  EXPECT_EQ(std::get<KillCommand>(ParseCommand("kill", R"({"id":"v1"})")).id, "v1");
  EXPECT_EQ(std::get<ResetCommand>(ParseCommand("reset", R"({"id":"v1"})")).id, "v1");
}

}  // namespace
}  // namespace sleigh::web
