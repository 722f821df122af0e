// The CVODE adapter: exact stop times, restarts after discontinuities, faults as statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh {
namespace {

TEST(Integrator, NeverEvaluatesPastTheStopTime) {
  const auto model = models::MakeModel("viscous");
  sim::Integrator integrator(*model);
  integrator.Reset(0.0, model->DefaultInitialState());
  double latest = 0.0;
  auto torque = [&latest](double t, const double*) {
    latest = std::max(latest, t);
    return std::sin(t);
  };
  for (int k = 1; k <= 50; ++k) {
    ASSERT_TRUE(integrator.AdvanceTo(0.01 * k, torque).ok());
    EXPECT_DOUBLE_EQ(integrator.time(), 0.01 * k);
    EXPECT_LE(latest, 0.01 * k + 1e-15);
  }
}

// Zero-order hold: torque 0 then 1 from t = 1. With a restart at the jump the result equals two
// independent integrations; without it CVODE would difference across the discontinuity.
TEST(Integrator, RestartAtADiscontinuityMatchesAFreshStart) {
  const auto model = models::MakeModel("viscous");
  sim::IntegratorOptions tight;
  tight.rtol = 1e-11;
  tight.atol = 1e-13;
  const std::vector<double> x0{0, 0, 0, 0.3, 0.2};
  double held = 0.0;
  auto zoh = [&held](double, const double*) { return held; };

  sim::Integrator a(*model, tight);
  a.Reset(0.0, x0);
  ASSERT_TRUE(a.AdvanceTo(1.0, zoh).ok());
  held = 1.0;
  a.MarkDiscontinuity();
  ASSERT_TRUE(a.AdvanceTo(3.0, zoh).ok());
  EXPECT_EQ(a.stats().restarts, 1);

  held = 0.0;
  sim::Integrator b(*model, tight);
  b.Reset(0.0, x0);
  ASSERT_TRUE(b.AdvanceTo(1.0, zoh).ok());
  const std::vector<double> mid(b.state(), b.state() + 5);
  held = 1.0;
  b.Reset(1.0, mid);
  ASSERT_TRUE(b.AdvanceTo(3.0, zoh).ok());
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(a.state()[i], b.state()[i], 1e-9);
}

TEST(Integrator, NonFiniteInputBecomesAFaultWithCvodesReason) {
  const auto model = models::MakeModel("viscous");
  sim::Integrator integrator(*model);
  integrator.Reset(0.0, std::vector<double>{0, 0, 0, 0.5, 0.1});
  auto torque = [](double t, const double*) {
    return t < 1.0 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  };
  const sim::AdvanceResult r = integrator.AdvanceTo(5.0, torque);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status, sim::Status::kFault);
  EXPECT_NE(r.reason.find("CV_"), std::string::npos) << r.reason;
  // The state stays at the last good point, before the input went bad.
  EXPECT_LE(integrator.time(), 1.0 + 1e-9);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(std::isfinite(integrator.state()[i]));
  // And the instance can be reset and used again.
  integrator.Reset(0.0, std::vector<double>{0, 0, 0, 0.5, 0.1});
  EXPECT_TRUE(integrator.AdvanceTo(0.5, torque).ok());
}

TEST(Integrator, TooMuchWorkIsAFaultNotAnAbort) {
  const auto model = models::MakeModel("viscous");
  sim::IntegratorOptions options;
  options.max_steps_per_call = 5;
  sim::Integrator integrator(*model, options);
  integrator.Reset(0.0, model->DefaultInitialState());
  auto torque = [](double t, const double*) { return 2.0 * std::sin(t); };
  const auto r = integrator.AdvanceTo(100.0, torque);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.reason.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace sleigh
