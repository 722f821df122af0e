// The generic engine (M, V, W, R, S with AutoDiff) and the printed closed forms agree on random
// states: the closed forms are fast paths, the engine is the derivation from the Lagrangian.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sleigh/models/model.h"

namespace sleigh {
namespace {

// Random states (angles and coordinates in [-3, 3], velocities in [-2, 2], torques in [-5, 5]).
void ExpectAgreement(const std::string& id, const models::ParamMap& params) {
  const auto fast = models::MakeModel(id, params, models::EvalPath::kClosedForm);
  const auto engine = models::MakeModel(id, params, models::EvalPath::kEngine);
  const int n = fast->nx();
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0), velocity(-2.0, 2.0),
      torque(-5.0, 5.0);
  std::vector<double> x(n), a(n), b(n);
  for (int trial = 0; trial < 200; ++trial) {
    for (int i = 0; i < n; ++i) x[i] = i < fast->nq() ? coordinate(rng) : velocity(rng);
    const double tau = fast->actuated() ? torque(rng) : 0.0;
    double la = 0.0, lb = 0.0;
    ASSERT_TRUE(fast->Derivatives(x.data(), tau, a.data(), &la));
    ASSERT_TRUE(engine->Derivatives(x.data(), tau, b.data(), &lb));
    // Relative 1e-9 of the vector's scale: both are a few dozen flops from the same inputs, the
    // engine solving a small LDL^T system, so agreement is near machine precision.
    double scale = 1.0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::abs(a[i]));
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(a[i], b[i], 1e-9 * scale)
          << id << " " << fast->StateNames()[i] << " trial " << trial;
    EXPECT_NEAR(la, lb, 1e-9 * std::max(1.0, std::abs(la))) << id << " lambda, trial " << trial;
  }
}

class EngineVsClosedForm : public ::testing::TestWithParam<std::string> {};

TEST_P(EngineVsClosedForm, AgreeOnRandomStates) { ExpectAgreement(GetParam(), {}); }

// Parameters the defaults leave at zero or at special values (dissipation, quartic spring,
// negative k1, gamma != 1/12, large eps).
TEST(EngineVsClosedFormParams, AgreeWithOtherParameters) {
  ExpectAgreement(
      "passive_rotor",
      {{"m_c", 2.0}, {"I_c", 0.3}, {"m_r", 0.7}, {"I_r", 0.05}, {"a", 0.6}, {"b", 0.8}});
  ExpectAgreement("elastic_rotor", {{"eps", 0.6},
                                    {"K", 0.7},
                                    {"k1", -2.0},
                                    {"k2", 0.5},
                                    {"c_u", 0.3},
                                    {"c_omega", 0.2},
                                    {"c_delta", 0.1}});
  ExpectAgreement(
      "two_link",
      {{"eps", 0.7}, {"gamma", 0.2}, {"K", 2.5}, {"c_u", 0.1}, {"c_omega", 0.4}, {"c_delta", 3.0}});
  ExpectAgreement("one_link", {{"gamma", 0.3}, {"c_u", 2.0}, {"c_omega", 0.1}});
}

INSTANTIATE_TEST_SUITE_P(PrintedModels, EngineVsClosedForm,
                         ::testing::Values("chaplygin", "viscous", "passive_rotor", "elastic_rotor",
                                           "two_link", "one_link"));

}  // namespace
}  // namespace sleigh
