// Speed goals by shooting, cross-checked on the viscous sleigh where harmonic balance exists.
#include <gtest/gtest.h>

#include "sleigh/control/shooting.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/closed_loop.h"

namespace sleigh {
namespace {

TEST(Shooting, AgreesWithHarmonicBalanceOnTheViscousSleigh) {
  const auto model = models::MakeModel("viscous");
  for (double v : {0.2, 0.5}) {
    const auto shooting = control::SolveSpeedByShooting(*model, v, 1.0);
    const auto hb = control::SolveSpeed(models::ViscousParams{}, v, 1.0);
    ASSERT_TRUE(shooting.report.converged) << shooting.report.message;
    EXPECT_NEAR(shooting.orbit.speed, v, 1e-4 * v);  // the Illinois stopping tolerance
    // Harmonic balance truncates at 2 Omega; the exact orbit needs 0.005 % (v = 0.2) to
    // 0.03 % (v = 0.5) less amplitude. 0.1 % holds both with margin.
    EXPECT_NEAR(shooting.A / hb.A, 1.0, 1e-3) << v;
    EXPECT_NEAR(shooting.orbit.turn_rate, 0.0, 1e-8);  // straight on average
    // The orbit is a fixed point of the period map.
    EXPECT_LT(shooting.orbit.report.residual, 1e-7);
  }
}

TEST(Shooting, RefusesUnreachableSpeedsAndBadInput) {
  const auto model = models::MakeModel("viscous");
  const auto plan = control::SolveSpeedByShooting(*model, 5.0, 1.0);  // peak ~1.2 m/s
  EXPECT_FALSE(plan.report.converged);
  EXPECT_FALSE(plan.report.message.empty());
  EXPECT_THROW(control::SolveSpeedByShooting(*model, 0.0, 1.0), models::ParameterError);
  const auto chaplygin = models::MakeModel("chaplygin");
  EXPECT_THROW(control::SolveSpeedByShooting(*chaplygin, 0.2, 1.0), models::ParameterError);
}

}  // namespace
}  // namespace sleigh

namespace sleigh {
namespace {

// Beyond the dissertation: a speed goal on the compliant sleigh (no harmonic balance exists for
// it). From rest in the closed well the forced sleigh moves into the open well and runs forward;
// the shooting plan's amplitude plus the outer loop hold 0.5 m/s. Measured: e_v = 1e-4 at 600 s.
TEST(Shooting, SpeedGoalOnTheCompliantSleigh) {
  const auto model = models::MakeModel("compliant");
  control::SpeedHeadingGoal goal;
  goal.speed = 0.5;
  goal.Omega = 1.5;
  auto controller = control::MakeController(*model, goal, 0.0);
  EXPECT_EQ(controller->Status().method, "shooting");
  const auto r = sim::RunClosedLoop(*model, *controller, model->DefaultInitialState(), 0.0, 600.0,
                                    {}, nullptr);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(controller->Status().speed_error, 0.0, 0.01);
}

// Between A ~ 1.34 and above, the compliant sleigh's forced response jumps from backing at
// 0.03 m/s to running forward at 0.2 m/s: speeds in the gap are refused with the reason.
TEST(Shooting, RefusesSpeedsInAJumpOfTheResponse) {
  const auto model = models::MakeModel("compliant");
  const auto plan = control::SolveSpeedByShooting(*model, 0.1, 1.5);
  EXPECT_FALSE(plan.report.converged);
  EXPECT_NE(plan.report.message.find("jumps"), std::string::npos) << plan.report.message;
  control::SpeedHeadingGoal goal;
  goal.speed = 0.1;
  goal.Omega = 1.5;
  EXPECT_THROW(control::MakeController(*model, goal), models::ParameterError);
}

}  // namespace
}  // namespace sleigh
