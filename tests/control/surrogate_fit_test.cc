// Surrogate fit (3.13) and the NNLS solver behind it.
#include <gtest/gtest.h>

#include <random>

#include "sleigh/control/surrogate_fit.h"

namespace sleigh {
namespace {

TEST(SurrogateFit, RecoversTheSleighThatProducedTheHarmonics) {
  for (auto wave : {control::Wave::kSin, control::Wave::kCos}) {
    const models::ViscousParams truth{1.3, 0.7, 0.8, 0.6};
    control::SinCycle h;
    if (wave == control::Wave::kSin) {
      h = control::SolveForward(truth, 2.0, 1.5).cycle;
    } else {
      // A cos(W t) = A sin(W (t + T/4)): shift the sine solution a quarter period.
      const auto s = control::SolveForward(truth, 2.0, 1.5).cycle;
      h = {s.u_c, -s.A_u, -s.B_u, -s.B_w, s.A_w};
    }
    const auto fit = control::FitSurrogate(h, 2.0, 1.5, wave);
    ASSERT_TRUE(fit.converged) << fit.message;
    // The harmonics satisfy (3.6) to 1e-12, so the system is consistent and the fit exact.
    EXPECT_NEAR(fit.m, 1.3, 1e-8);
    EXPECT_NEAR(fit.b, 0.8, 1e-8);
    EXPECT_NEAR(fit.c, 0.6, 1e-8);
    EXPECT_NEAR(fit.I, 0.7, 1e-8);
    EXPECT_LT(fit.residual, 1e-9);
  }
}

TEST(SurrogateFit, IsStableUnderSmallMeasurementNoise) {
  const models::ViscousParams truth{};
  const auto clean = control::SolveForward(truth, 2.0, 1.0).cycle;
  std::mt19937 rng(313);
  std::normal_distribution<double> noise(0.0, 1e-4);
  for (int trial = 0; trial < 20; ++trial) {
    control::SinCycle h = clean;
    h.u_c += noise(rng), h.A_u += noise(rng), h.B_u += noise(rng), h.A_w += noise(rng),
        h.B_w += noise(rng);
    const auto fit = control::FitSurrogate(h, 2.0, 1.0);
    ASSERT_TRUE(fit.converged);
    // Noise of 1e-4 on harmonics of size 0.1-0.8 moves the parameters by well under 1 %.
    EXPECT_NEAR(fit.m, truth.m, 0.01);
    EXPECT_NEAR(fit.c, truth.c, 0.01);
    EXPECT_NEAR(fit.mb / fit.m, truth.b, 0.01);
  }
}

// NNLS against brute force over all 2^n active sets on random problems: the feasible
// unconstrained-on-a-subset solution with the least residual is the optimum.
TEST(Nnls, MatchesBruteForceOverActiveSets) {
  std::mt19937 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::MatrixXd C(5, 4);
    Eigen::VectorXd d(5);
    for (int i = 0; i < 5; ++i) {
      d(i) = g(rng);
      for (int j = 0; j < 4; ++j) C(i, j) = g(rng);
    }
    const Eigen::VectorXd x = control::SolveNonNegativeLeastSquares(C, d);
    double best = 1e300;
    for (int mask = 0; mask < 16; ++mask) {
      std::vector<int> idx;
      for (int j = 0; j < 4; ++j)
        if (mask & (1 << j)) idx.push_back(j);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(4);
      if (!idx.empty()) {
        Eigen::MatrixXd Cs(5, idx.size());
        for (size_t k = 0; k < idx.size(); ++k) Cs.col(k) = C.col(idx[k]);
        const Eigen::VectorXd zs = Cs.colPivHouseholderQr().solve(d);
        bool feasible = true;
        for (size_t k = 0; k < idx.size(); ++k)
          feasible = feasible && zs(k) >= 0.0, z(idx[k]) = zs(k);
        if (!feasible) continue;
      }
      best = std::min(best, (C * z - d).norm());
    }
    EXPECT_TRUE((x.array() >= 0.0).all());
    EXPECT_NEAR((C * x - d).norm(), best, 1e-10) << "trial " << trial;
  }
}

}  // namespace
}  // namespace sleigh
