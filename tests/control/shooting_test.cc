// Speed goals by shooting, cross-checked on the viscous sleigh where harmonic balance exists.
#include <gtest/gtest.h>

#include "sleigh/control/shooting.h"
#include "sleigh/models/model.h"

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
