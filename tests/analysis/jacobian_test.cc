// The AutoDiff Jacobian of the reduced dynamics (Model::StateJacobian, engine.h) and the
// energy gradient, against central differences of Derivatives / Energy on random states of
// every catalogue model (closed-form models: the difference quotient runs on the closed form,
// the Jacobian on the engine, so this also holds the two equal to first order).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sleigh/models/model.h"

namespace sleigh {
namespace {

class StateJacobian : public ::testing::TestWithParam<std::string> {};

// The state's range: coordinates in [-1, 1] around the default state (the Kresling segment
// exists only near its wells), velocities in [-1, 1], torques in [-2, 2].
TEST_P(StateJacobian, EqualsCentralDifferences) {
  const auto model = models::MakeModel(GetParam());
  const int n = model->nx();
  std::mt19937 rng(20261219);
  std::uniform_real_distribution<double> offset(-1.0, 1.0), velocity(-1.0, 1.0), torque(-2.0, 2.0);
  const std::vector<double> base = model->DefaultInitialState();
  std::vector<double> x(n), J(n * n), J_tau(n), a(n), b(n), grad(n);
  for (int trial = 0; trial < 40; ++trial) {
    for (int i = 0; i < n; ++i)
      x[i] = i < model->nq() ? base[i] + 0.3 * offset(rng) : velocity(rng);
    const double tau = model->actuated() ? torque(rng) : 0.0;
    ASSERT_TRUE(model->StateJacobian(x.data(), tau, J.data(), J_tau.data())) << trial;
    // Central differences with h = 1e-6: truncation h^2 |f'''| ~ 1e-12 and round-off
    // eps |f| / h ~ 1e-10 on O(1-10) entries; the bound 1e-6 of the column scale leaves room for
    // the Kresling segment's stiff potential (K = 5e4, second derivatives ~ 1e5).
    const double h = 1e-6;
    double scale = 1.0;
    for (double v : J) scale = std::max(scale, std::abs(v));
    for (int j = 0; j <= n; ++j) {
      std::vector<double> xp = x, xm = x;
      double tp = tau, tm = tau;
      if (j < n)
        xp[j] += h, xm[j] -= h;
      else
        tp += h, tm -= h;
      ASSERT_TRUE(model->Derivatives(xp.data(), tp, a.data(), nullptr));
      ASSERT_TRUE(model->Derivatives(xm.data(), tm, b.data(), nullptr));
      for (int i = 0; i < n; ++i) {
        const double fd = (a[i] - b[i]) / (2.0 * h);
        const double ad = j < n ? J[i + n * j] : J_tau[i];
        EXPECT_NEAR(ad, fd, 1e-6 * scale)
            << GetParam() << " d" << model->StateNames()[i] << "/d"
            << (j < n ? model->StateNames()[j] : "tau") << " trial " << trial;
      }
    }
    // The energy gradient against differences of Energy (same step and bound).
    const double E = model->EnergyGradient(x.data(), grad.data());
    EXPECT_NEAR(E, model->Energy(x.data()), 1e-12 * std::max(1.0, std::abs(E)));
    for (int j = 0; j < n; ++j) {
      std::vector<double> xp = x, xm = x;
      xp[j] += h, xm[j] -= h;
      const double fd = (model->Energy(xp.data()) - model->Energy(xm.data())) / (2.0 * h);
      EXPECT_NEAR(grad[j], fd, 1e-6 * std::max(1.0, std::abs(E))) << GetParam() << " dE/d" << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, StateJacobian,
                         ::testing::Values("chaplygin", "viscous", "passive_rotor", "elastic_rotor",
                                           "two_link", "one_link", "compliant", "kresling"));

// The pose does not enter the body-frame equations (SE(2) symmetry): d(u, omega)/d(x, y, theta)
// is zero, which is what lets the analyses work on the reduced state alone.
TEST(StateJacobianSymmetry, ReducedRatesIgnoreThePose) {
  const auto model = models::MakeModel("elastic_rotor", {{"k2", 1.0}, {"c_u", 0.2}});
  const int n = model->nx();
  std::vector<double> x{0.3, -0.2, 1.1, 0.4, 0.5, -0.3, 0.2}, J(n * n);
  ASSERT_TRUE(model->StateJacobian(x.data(), 0.5, J.data(), nullptr));
  for (int i = model->nq(); i < n; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(J[i + n * j], 0.0) << i << " " << j;
}

}  // namespace
}  // namespace sleigh
