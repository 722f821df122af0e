// Speed and heading with one periodic torque: a 90 degree turn at constant speed (Fig. 3.6 / 3.8).
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/control/controller.h"
#include "sleigh/control/speed_heading.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/closed_loop.h"

namespace sleigh {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct TurnResult {
  control::ControllerStatus before, after;
  double max_torque = 0.0;
};

// heading 0 for 100 s, then heading pi/2 until 300 s, at 0.2 m/s (Fig. 3.1's sleigh).
TurnResult Turn(control::HeadingLaw law) {
  const auto model = models::MakeModel("viscous");
  control::SpeedHeadingGoal goal;
  goal.speed = 0.2;
  goal.heading = 0.0;
  goal.law = law;
  sim::ClosedLoopOptions options;
  sim::Integrator integrator(*model, options.integrator);
  integrator.Reset(0.0, model->DefaultInitialState());
  TurnResult r;
  auto first = control::MakeController(*model, goal, 0.0);
  EXPECT_TRUE(sim::ContinueClosedLoop(&integrator, *first, 100.0, options, nullptr).ok());
  r.before = first->Status();
  goal.heading = kPi / 2.0;
  auto second = control::MakeController(*model, goal, 100.0);
  EXPECT_TRUE(sim::ContinueClosedLoop(&integrator, *second, 300.0, options,
                                      [&](double, const double*, double tau) {
                                        r.max_torque = std::max(r.max_torque, std::abs(tau));
                                      })
                  .ok());
  r.after = second->Status();
  return r;
}

// Proportional law (4.4). Measured after the turn: |e_v| < 1e-4, |heading error| < 1e-4 rad.
TEST(SpeedHeading, ProportionalLawTurnsNinetyDegrees) {
  const TurnResult r = Turn(control::HeadingLaw::kProportional);
  EXPECT_LT(std::abs(r.before.heading_error), 0.02);
  EXPECT_LT(std::abs(r.after.speed_error), 0.01);
  EXPECT_LT(std::abs(r.after.heading_error), 0.01);
  EXPECT_TRUE(r.after.converged);
  EXPECT_LT(r.max_torque, 2.0);
}

// Integral law (3.11)-(3.12): slower, as the text says. Measured after the turn: |e_v| < 1e-4,
// |heading error| < 1e-3 rad; tau_I stays much smaller than A.
TEST(SpeedHeading, IntegralLawTurnsNinetyDegrees) {
  const TurnResult r = Turn(control::HeadingLaw::kIntegral);
  EXPECT_LT(std::abs(r.after.speed_error), 0.01);
  EXPECT_LT(std::abs(r.after.heading_error), 0.02);
  EXPECT_LT(std::abs(r.after.tau0), 0.1 * r.after.A);  // tau_I << A (Fig. 3.6)
  EXPECT_EQ(r.after.method, "harmonic_balance_ch3");
}

// Controller contract: Update returns true only for discontinuous changes (here: the outer
// loop's re-plan once per period). The integral term changes at every update, so it ramps over
// the next interval instead of jumping: at every other update the torque just before and just
// after is the same.
TEST(SpeedHeading, IntegralLawTorqueIsContinuousAcrossUpdates) {
  const auto model = models::MakeModel("viscous");
  control::SpeedHeadingGoal goal;
  goal.speed = 0.2;
  goal.heading = 1.0;
  goal.law = control::HeadingLaw::kIntegral;
  auto controller = control::MakeController(*model, goal, 0.0);
  sim::Integrator integrator(*model);
  integrator.Reset(0.0, model->DefaultInitialState());
  auto torque = [&controller](double t, const double* x) { return controller->Torque(t, x); };
  double tau_I_min = 1e9, tau_I_max = -1e9;
  int replans = 0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = 0.01 * k;
    if (k > 0) {
      ASSERT_TRUE(integrator.AdvanceTo(t, torque).ok());
    }
    const double before = controller->Torque(t, integrator.state());
    if (controller->Update(t, integrator.state())) {
      ++replans;
    } else {
      EXPECT_NEAR(controller->Torque(t, integrator.state()), before, 1e-12) << t;
    }
    tau_I_min = std::min(tau_I_min, controller->Status().tau0);
    tau_I_max = std::max(tau_I_max, controller->Status().tau0);
  }
  EXPECT_GT(tau_I_max - tau_I_min, 1e-3);  // the integral term did move
  EXPECT_LE(replans, 5);                   // 30 s: at most one re-plan per 2 pi s period
}

TEST(SpeedHeading, RejectsBadGoalsWithMessages) {
  const auto model = models::MakeModel("viscous");
  control::SpeedHeadingGoal goal;
  goal.speed = -0.2;
  try {
    control::MakeController(*model, goal);
    ADD_FAILURE() << "negative speed accepted";
  } catch (const models::ParameterError& e) {
    EXPECT_EQ(e.name(), "speed");
  }
  goal.speed = 0.2;
  goal.Omega = 0.0;
  EXPECT_THROW(control::MakeController(*model, goal), models::ParameterError);
  goal.Omega = 1.0;
  goal.speed = 20.0;  // beyond the efficient branch (peak ~1.2 m/s at Omega = 1)
  EXPECT_THROW(control::MakeController(*model, goal), models::ParameterError);
  const auto chaplygin = models::MakeModel("chaplygin");
  goal.speed = 0.2;
  EXPECT_THROW(control::MakeController(*chaplygin, goal), models::ParameterError);  // no actuator
}

}  // namespace
}  // namespace sleigh
