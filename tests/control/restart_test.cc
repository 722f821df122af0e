// Controller::Restart (controller.h), what the server's reset uses: after a run has changed the
// controller's state, a restart at t gives exactly the torque of a controller made afresh at t
// (open loop, harmonic balance, path following, well switching) or, for the shooting speed plan,
// of the copy taken right after planning. Each case also checks that the running controller's
// torque differs at the same (t, x), so a Restart that copied the running state, or that took
// the phase from the wrong time, would fail here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/control/shooting.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/closed_loop.h"

namespace sleigh {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Runs `controller` from the model's default state over [t0, t_end] (updates every 0.01 s, as
// the server's ticks) and returns the final state.
std::vector<double> RunFromRest(const models::Model& model, control::Controller& controller,
                                double t0, double t_end) {
  std::vector<double> x = model.DefaultInitialState();
  const auto r = sim::RunClosedLoop(
      model, controller, x, t0, t_end, {},
      [&](double, const double* state, double) { x.assign(state, state + x.size()); });
  EXPECT_TRUE(r.ok()) << r.reason;
  return x;
}

// States to evaluate at: the run's final state and the model's default state.
std::vector<std::vector<double>> Probes(const models::Model& model,
                                        const std::vector<double>& end) {
  return {end, model.DefaultInitialState()};
}

// `restarted` and `reference` give the same torque at the same (t, x) over one forcing period
// after t1, and the same plan in their status.
void ExpectSameController(const control::Controller& restarted,
                          const control::Controller& reference, double t1, double period,
                          const std::vector<std::vector<double>>& states) {
  for (const auto& x : states)
    for (int k = 0; k <= 8; ++k) {
      const double t = t1 + k * period / 8.0;
      EXPECT_EQ(restarted.Torque(t, x.data()), reference.Torque(t, x.data())) << "t = " << t;
    }
  const control::ControllerStatus a = restarted.Status(), b = reference.Status();
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.converged, b.converged);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.Omega, b.Omega);
  EXPECT_EQ(a.tau0, b.tau0);
  ASSERT_EQ(a.plan.size(), b.plan.size());
  for (size_t i = 0; i < a.plan.size(); ++i) {
    EXPECT_EQ(a.plan[i].first, b.plan[i].first);
    if (!(std::isnan(a.plan[i].second) && std::isnan(b.plan[i].second))) {
      EXPECT_EQ(a.plan[i].second, b.plan[i].second) << a.plan[i].first;
    }
  }
}

// The running controller is no longer what a restart gives: its torque differs somewhere.
bool DiffersSomewhere(const control::Controller& running, const control::Controller& restarted,
                      double t1, double period, const std::vector<std::vector<double>>& states) {
  for (const auto& x : states)
    for (int k = 0; k <= 8; ++k) {
      const double t = t1 + k * period / 8.0;
      if (running.Torque(t, x.data()) != restarted.Torque(t, x.data())) return true;
    }
  return false;
}

// Made at t0, run to t1, restarted at t1; compared with MakeController at t1.
void ExpectRestartIsFresh(const models::Model& model, const control::Goal& goal, double t0,
                          double t1, double period, bool state_changes = true) {
  auto running = control::MakeController(model, goal, t0);
  const std::vector<double> end = RunFromRest(model, *running, t0, t1);
  const auto restarted = running->Restart(t1);
  const auto fresh = control::MakeController(model, goal, t1);
  const auto states = Probes(model, end);
  ExpectSameController(*restarted, *fresh, t1, period, states);
  if (state_changes) {
    EXPECT_TRUE(DiffersSomewhere(*running, *restarted, t1, period, states));
  }
}

TEST(Restart, OpenLoopIsMadeAgain) {
  const auto model = models::MakeModel("viscous");
  control::PeriodicGoal goal;
  goal.torque.A = 2.0;
  goal.torque.Omega = 1.0;
  // No state and no phase of its own (tau(t) in absolute time): nothing for the run to change.
  ExpectRestartIsFresh(*model, goal, 0.0, 7.3, 2.0 * kPi, /*state_changes=*/false);
}

// Harmonic balance with the outer speed loop: after 40 s (six periods) the commanded speed has
// moved and the plan was solved again; the forcing phase of a restart counts from t1 = 40.3, not
// a whole number of periods after t0.
TEST(Restart, ProportionalSpeedHeadingIsSolvedAgainAtT) {
  const auto model = models::MakeModel("viscous");
  control::SpeedHeadingGoal goal;
  goal.speed = 0.2;
  goal.heading = 0.5;
  ExpectRestartIsFresh(*model, goal, 0.0, 40.3, 2.0 * kPi);
}

// The integral law adds the moving-window heading integral tau_I, which a restart drops.
TEST(Restart, IntegralSpeedHeadingIsSolvedAgainAtT) {
  const auto model = models::MakeModel("viscous");
  control::SpeedHeadingGoal goal;
  goal.speed = 0.2;
  goal.heading = 0.5;
  goal.law = control::HeadingLaw::kIntegral;
  ExpectRestartIsFresh(*model, goal, 0.0, 40.3, 2.0 * kPi);
}

TEST(Restart, PathFollowerIsPlannedAgainAtT) {
  const auto model = models::MakeModel("viscous", {{"m", 1.0}, {"I", 1.0}, {"b", 1.0}, {"c", 1.0}});
  control::PathGoal goal;
  goal.path = control::CirclePath{0.0, 3.0, 3.0, false};
  goal.speed = 0.2;
  ExpectRestartIsFresh(*model, goal, 0.0, 40.3, 2.0 * kPi);
}

// After the switch the running controller applies the periodic input; a restart is back on the
// PD law towards the same well.
TEST(Restart, WellSwitchStartsThePdAgain) {
  const auto model = models::MakeModel("kresling");
  control::WellGoal goal;
  goal.well = 0;
  goal.tolerance = 0.07;
  goal.resume.A = 100.0;
  goal.resume.Omega = 1.0;
  auto running = control::MakeController(*model, goal, 0.0);
  RunFromRest(*model, *running, 0.0, 6.0);
  ASSERT_TRUE(running->Status().converged) << "the switch happens at 2.67 s (well_switch_test)";
  const auto restarted = running->Restart(6.0);
  EXPECT_FALSE(restarted->Status().converged);
  ExpectRestartIsFresh(*model, goal, 0.0, 6.0, 2.0 * kPi);
}

// The shooting plan is not solved again: the restart is the controller as planned, phase from
// the t0 the goal was set at. The outer loop has moved the running amplitude by t1.
TEST(Restart, ShootingReusesThePlanAsPlanned) {
  const auto model = models::MakeModel("compliant");
  control::SpeedHeadingGoal goal;  // Shooting.SpeedGoalOnTheCompliantSleigh's goal
  goal.speed = 0.5;
  goal.Omega = 1.5;
  const double t0 = 0.7, t1 = 20.3, period = 2.0 * kPi / goal.Omega;
  control::ShootingSpeedController running(*model, goal, t0);
  const control::ShootingSpeedController as_planned = running;
  const std::vector<double> end = RunFromRest(*model, running, t0, t1);
  ASSERT_NE(running.Status().A, as_planned.Status().A) << "the outer loop has not adjusted A";
  const auto restarted = running.Restart(t1);
  const auto states = Probes(*model, end);
  ExpectSameController(*restarted, as_planned, t1, period, states);
  EXPECT_TRUE(std::isfinite(running.Status().measured_speed));
  EXPECT_TRUE(std::isnan(restarted->Status().measured_speed)) << "nothing measured yet";
  EXPECT_TRUE(DiffersSomewhere(running, *restarted, t1, period, states));
  // A restart of the restart is the same plan again.
  ExpectSameController(*restarted->Restart(40.0), as_planned, t1, period, states);
}

}  // namespace
}  // namespace sleigh
