// One-link sleigh of Ch. 7: its equations are the viscous sleigh's (3.1)-(3.2) with m = b = 1,
// I = 5 gamma and (x, y) at P; power balance; parameter validation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "numerics.h"
#include "sleigh/models/model.h"

namespace sleigh {
namespace {

using testing::ExpectRejected;

TEST(OneLink, ReducedEquationsAreTheViscousSleighs) {
  const double gamma = 0.1, c_u = 0.7;
  const auto one =
      models::MakeModel("one_link", {{"gamma", gamma}, {"c_u", c_u}, {"c_omega", 0.0}});
  const auto viscous =
      models::MakeModel("viscous", {{"m", 1.0}, {"b", 1.0}, {"I", 5.0 * gamma}, {"c", c_u}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int i = 0; i < 50; ++i) {
    const double x[5] = {d(rng), d(rng), d(rng), d(rng), d(rng)}, tau = d(rng);
    double a[5], b[5], la = 0.0, lb = 0.0;
    ASSERT_TRUE(one->Derivatives(x, tau, a, &la));
    ASSERT_TRUE(viscous->Derivatives(x, tau, b, &lb));
    // Same (u_dot, omega_dot) and, the constraint force being the same force at P, lambda.
    EXPECT_NEAR(a[3], b[3], 1e-14);
    EXPECT_NEAR(a[4], b[4], 1e-14);
    EXPECT_NEAR(la, lb, 1e-13);
    // (x, y) is P here and C for viscous: x_dot differs by the b omega sin theta term.
    EXPECT_NEAR(a[0], x[3] * std::cos(x[2]), 1e-15);
    EXPECT_NEAR(b[0], x[3] * std::cos(x[2]) - x[4] * std::sin(x[2]), 1e-14);
  }
}

TEST(OneLink, EnergyBalanceWithDissipationAndTorque) {
  const auto model = models::MakeModel("one_link", {{"c_u", 0.4}, {"c_omega", 0.3}});
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  for (int i = 0; i < 50; ++i) {
    const std::vector<double> x{d(rng), d(rng), d(rng), d(rng), d(rng)};
    const double tau = d(rng), u = x[3], w = x[4];
    // E = 1/2 (u^2 + (5 gamma + 1) omega^2); dE/dt = tau omega - c_u u^2 - c_omega omega^2.
    EXPECT_NEAR(model->Energy(x.data()), 0.5 * (u * u + (5.0 / 12.0 + 1.0) * w * w), 1e-14);
    EXPECT_NEAR(testing::NumericalEnergyRate(*model, x, tau), tau * w - 0.4 * u * u - 0.3 * w * w,
                1e-8);
  }
}

TEST(OneLink, RejectsBadParametersByName) {
  auto make = [](models::ParamMap p) { return [p] { models::MakeModel("one_link", p); }; };
  ExpectRejected(make({{"gamma", -1.0}}), "gamma");
  ExpectRejected(make({{"c_u", NAN}}), "c_u");
  ExpectRejected(make({{"c_omega", -1.0}}), "c_omega");
  ExpectRejected(make({{"eps", 0.1}}), "eps");
}

}  // namespace
}  // namespace sleigh
