// The passive rotor's closed-form Jacobian (closed_form_jacobian.h) against the engine's nested
// AutoDiff Jacobian and against Richardson-extrapolated differences of the closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sleigh/models/model.h"

namespace sleigh {
namespace {

// Both are exact derivatives of fields equal to ~1e-12 (engine_vs_closed_form_test): 1e-9 of
// the Jacobian's scale is round-off room, and a missing or wrong term is O(1) of it. Random
// states with the tests' usual ranges and with other parameters (the defaults' a = 0.1 b and
// small I_r hide no term: 0.6 and 0.05 here).
TEST(ClosedFormJacobian, PassiveRotorEqualsTheEngine) {
  for (const models::ParamMap& params :
       {models::ParamMap{},
        models::ParamMap{
            {"m_c", 2.0}, {"I_c", 0.3}, {"m_r", 0.7}, {"I_r", 0.05}, {"a", 0.6}, {"b", 0.8}}}) {
    const auto fast = models::MakeModel("passive_rotor", params, models::EvalPath::kClosedForm);
    const auto engine = models::MakeModel("passive_rotor", params, models::EvalPath::kEngine);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> value(-3.0, 3.0);
    std::vector<double> x(7), a(49), b(49), ta(7), tb(7);
    for (int trial = 0; trial < 100; ++trial) {
      for (double& v : x) v = value(rng);
      ASSERT_TRUE(fast->StateJacobian(x.data(), 0.0, a.data(), ta.data()));
      ASSERT_TRUE(engine->StateJacobian(x.data(), 0.0, b.data(), tb.data()));
      double scale = 1.0;
      for (double v : a) scale = std::max(scale, std::abs(v));
      for (int k = 0; k < 49; ++k) EXPECT_NEAR(a[k], b[k], 1e-9 * scale) << k << " " << trial;
      for (int k = 0; k < 7; ++k) EXPECT_EQ(ta[k], 0.0);  // no input
    }
  }
}

// D = (4 D(h/2) - D(h)) / 3, h = 1e-4: truncation O(h^4 f^(5)) ~1e-16, round-off ~1e-12 of the
// field's O(1-10) scale; bound 1e-8 of the Jacobian's scale.
TEST(ClosedFormJacobian, PassiveRotorEqualsRichardsonDifferences) {
  const auto model = models::MakeModel("passive_rotor", {}, models::EvalPath::kClosedForm);
  const int n = model->nx();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  std::vector<double> x(n), jac(n * n), fp(n), fm(n), d1(n), d2(n);
  auto central = [&](int j, double h, std::vector<double>* d) {
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    model->Derivatives(xp.data(), 0.0, fp.data(), nullptr);
    model->Derivatives(xm.data(), 0.0, fm.data(), nullptr);
    for (int i = 0; i < n; ++i) (*d)[i] = (fp[i] - fm[i]) / (2.0 * h);
  };
  for (int trial = 0; trial < 40; ++trial) {
    for (double& v : x) v = value(rng);
    ASSERT_TRUE(model->StateJacobian(x.data(), 0.0, jac.data(), nullptr));
    double scale = 1.0;
    for (double v : jac) scale = std::max(scale, std::abs(v));
    for (int j = 0; j < n; ++j) {
      central(j, 1e-4, &d1);
      central(j, 0.5e-4, &d2);
      for (int i = 0; i < n; ++i)
        EXPECT_NEAR(jac[i + n * j], (4.0 * d2[i] - d1[i]) / 3.0, 1e-8 * scale)
            << model->StateNames()[i] << " / " << model->StateNames()[j] << " " << trial;
    }
  }
}

}  // namespace
}  // namespace sleigh
