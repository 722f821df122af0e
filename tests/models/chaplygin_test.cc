// Chaplygin sleigh, Example 2.0.1: conservation, constraint, asymptotics, constraint force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "simulation.h"
#include "sleigh/models/chaplygin.h"

namespace sleigh {
namespace {

using testing::Simulate;

TEST(Chaplygin, EnergyIsConstantOverHundredSeconds) {
  const auto model = models::MakeModel("chaplygin");
  const auto traj = Simulate(*model, model->DefaultInitialState(), 100.0, 0.5, testing::NoTorque,
                             testing::Tight());
  const double e0 = model->Energy(traj.front().x.data());
  ASSERT_GT(e0, 0.0);
  double worst = 0.0;
  for (const auto& s : traj) worst = std::max(worst, std::abs(model->Energy(s.x.data()) - e0) / e0);
  // CVODE at rtol 1e-12 over ~1e3 steps: the energy error is a sum of local errors, far below
  // the 1e-9 the issue asks for.
  EXPECT_LT(worst, 1e-9);
}

TEST(Chaplygin, ConstraintHoldsAlongTheTrajectory) {
  for (auto path : {models::EvalPath::kClosedForm, models::EvalPath::kEngine}) {
    const auto model = models::MakeModel("chaplygin", {}, path);
    const auto traj = Simulate(*model, {0.3, -0.2, 0.7, 0.4, 1.2}, 20.0, 0.25, testing::NoTorque);
    for (const auto& s : traj) {
      // q_dot = S(q) v lies in ker W by construction: only round-off remains.
      EXPECT_LT(std::abs(model->ConstraintVelocity(s.x.data())), 1e-13) << "t = " << s.t;
    }
  }
}

// u_dot = b w^2, w_dot = -k u w with k = m b/(J + m b^2) conserves u^2 + (b/k) w^2 = U^2, so
// from u(0) = 0: u(t) = U tanh(k U t), U = w0 sqrt(b/k); w -> 0 and u -> U = sqrt(2E/m) > 0.
TEST(Chaplygin, MatchesTheExactSolutionAndSettlesOnAStraightLine) {
  const models::ParamMap params{{"m", 2.0}, {"J", 0.5}, {"b", 0.8}};
  const auto model = models::MakeModel("chaplygin", params);
  const double m = 2.0, J = 0.5, b = 0.8, w0 = 1.0;
  const double k = m * b / (J + m * b * b), U = w0 * std::sqrt(b / k);
  const auto traj =
      Simulate(*model, {0, 0, 0, 0.0, w0}, 100.0, 1.0, testing::NoTorque, testing::Tight());
  for (const auto& s : traj) EXPECT_NEAR(s.x[3], U * std::tanh(k * U * s.t), 1e-9) << s.t;
  const auto& end = traj.back().x;
  EXPECT_LT(std::abs(end[4]), 1e-12);  // omega decays like exp(-k U t): e^-93 at t = 100
  EXPECT_GT(end[3], 0.0);
  EXPECT_NEAR(end[3], std::sqrt(2.0 * model->Energy(end.data()) / m), 1e-10);
}

// The engine's multiplier, computed from (2.5) with W as in the header, equals (2.15).
TEST(Chaplygin, EngineConstraintForceEqualsEquation215) {
  const double m = 1.3, J = 0.7, b = 0.9;
  const auto engine =
      models::MakeModel("chaplygin", {{"m", m}, {"J", J}, {"b", b}}, models::EvalPath::kEngine);
  std::mt19937 rng(215);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const double x[5] = {d(rng), d(rng), d(rng), d(rng), d(rng)};
    double xdot[5], lambda = 0.0;
    ASSERT_TRUE(engine->Derivatives(x, 0.0, xdot, &lambda));
    const double expected = J * m * x[3] * x[4] / (J + m * b * b);
    EXPECT_NEAR(lambda, expected, 1e-12 * (1.0 + std::abs(expected)));
  }
}

}  // namespace
}  // namespace sleigh
