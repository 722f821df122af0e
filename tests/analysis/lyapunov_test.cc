// Lyapunov spectra with known answers: a linear system, the Chaplygin sleigh's limit line, and the
// sum rule (sum of exponents = mean divergence) with the two zero exponents of an
// energy-conserving flow on the passive rotor sleigh.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sleigh/analysis/energy_scaling.h"
#include "sleigh/analysis/lyapunov.h"
#include "sleigh/models/model.h"

namespace sleigh {
namespace {

// x_dot = A x with A = U B U^T, B = blockdiag(0.3, [[-0.1, -2], [2, -0.1]], -1), U a fixed
// rotation: normal, so each invariant subspace grows exactly like e^(Re lambda t), and the
// exponents are the real parts 0.3, -0.1, -0.1, -1.
class LinearSystem final : public analysis::DifferentiableSystem {
 public:
  LinearSystem() {
    Eigen::Matrix4d B = Eigen::Matrix4d::Zero();
    B(0, 0) = 0.3;
    B(1, 1) = B(2, 2) = -0.1;
    B(1, 2) = -2.0;
    B(2, 1) = 2.0;
    B(3, 3) = -1.0;
    Eigen::Matrix4d G;
    G << 1, 2, 0, -1, 0.5, 1, 3, 0, -2, 0, 1, 1, 1, -1, 0.5, 2;
    const Eigen::Matrix4d U = Eigen::HouseholderQR<Eigen::Matrix4d>(G).householderQ();
    A_ = U * B * U.transpose();
  }
  int size() const override { return 4; }
  bool Rhs(double, const double* x, double* x_dot) const override {
    Eigen::Map<Eigen::Vector4d> out(x_dot);
    out = A_ * Eigen::Map<const Eigen::Vector4d>(x);
    return true;
  }
  bool Jacobian(double, const double*, double* jac) const override {
    Eigen::Map<Eigen::Matrix4d> out(jac);
    out = A_;
    return true;
  }
  double Trace() const { return A_.trace(); }

 private:
  Eigen::Matrix4d A_;
};

// Tolerances. For a normal A the finite-time exponent of the j-th vector differs from the limit
// only by log(1 / |projection of the initial frame|) / T, which is O(1) for a random frame
// (|log| < 5 with the fixed seed: projections > 0.7 %): 5 / T. The sum is the log of |det|,
// which QR preserves, so it carries no frame term: only CVODE's error, ~1e-9 per step here.
TEST(Lyapunov, LinearSystemHasTheRealPartsOfItsEigenvalues) {
  const LinearSystem system;
  analysis::LyapunovOptions o;
  o.transient = 0.0;
  o.duration = 2000.0;
  o.qr_interval = 0.5;
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-12;
  const auto r = analysis::LyapunovSpectrum(system, {0.0, 0.0, 0.0, 0.0}, o);
  ASSERT_EQ(r.exponents.size(), 4u);
  const double expected[] = {0.3, -0.1, -0.1, -1.0};
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(r.exponents[j], expected[j], 5.0 / o.duration) << j;
  EXPECT_NEAR(r.sum, system.Trace(), 1e-7);
  EXPECT_NEAR(r.mean_divergence, system.Trace(), 1e-9);
  EXPECT_EQ(r.steps, 4000);
  EXPECT_NEAR(r.time, 2000.0, 1e-9);
  ASSERT_FALSE(r.record_exponents.empty());
  EXPECT_NEAR(r.record_times.back(), 2000.0, 1e-9);
  EXPECT_EQ(r.record_exponents.back(), r.exponents);
  // The largest exponent alone (k = 1) is the same number: the first column's QR is its norm.
  o.count = 1;
  const auto one = analysis::LyapunovSpectrum(system, {0.0, 0.0, 0.0, 0.0}, o);
  ASSERT_EQ(one.exponents.size(), 1u);
  EXPECT_NEAR(one.exponents[0], 0.3, 5.0 / o.duration);
  EXPECT_TRUE(std::isnan(one.sum));
}

// Chaplygin sleigh (2.15): every orbit tends to the straight line omega = 0, u = u_inf =
// sqrt(2 E / m), where J = diag(0, -m b u_inf / (J + m b^2)): exponents 0 and
// -m b u_inf / (J + m b^2), an energy-conserving flow whose sum is NOT zero (the reduced flow
// contracts phase volume). With m = J = b = 1 and E = 1 (the default state): 0, -sqrt(2)/2; on
// E = 4 twice that (ScaleToEnergy is a time rescaling). The transient, 200 s, is 140 e-folds of
// the approach rate; the frame term is 5 / T; the sum is exact to integration error. Delta t =
// 1 s keeps the contracting vector above e^-1.42 = 0.24 within a step, so CVODE's absolute
// tolerance 1e-12 is a relative error below 5e-12 per step: 5e-12 / Delta t per second.
TEST(Lyapunov, ChaplyginSleighOnItsLimitLine) {
  const auto model = models::MakeModel("chaplygin");
  analysis::LyapunovOptions o;
  o.transient = 200.0;
  o.duration = 4000.0;
  o.qr_interval = 1.0;
  o.integrator.rtol = 1e-10;
  o.integrator.atol = 1e-12;
  for (double E : {1.0, 4.0}) {
    const auto x0 = analysis::ScaleToEnergy(*model, model->DefaultInitialState(), E);
    EXPECT_NEAR(model->Energy(x0.data()), E, 1e-12);
    const auto r = analysis::LyapunovSpectrum(*model, x0, o);
    const double lambda = -std::sqrt(2.0 * E) / 2.0;
    EXPECT_EQ(r.coordinates, (std::vector<int>{3, 4}));  // u, omega: the pose is left out
    ASSERT_EQ(r.exponents.size(), 2u);
    EXPECT_NEAR(r.exponents[0], 0.0, 5.0 / o.duration) << "E = " << E;
    EXPECT_NEAR(r.exponents[1], lambda, 5.0 / o.duration) << "E = " << E;
    EXPECT_NEAR(r.sum, lambda, 1e-8) << "E = " << E;
    EXPECT_NEAR(r.mean_divergence, lambda, 1e-8) << "E = " << E;
  }
}

// Passive rotor sleigh (Ch. 5), on the default parameters and Fig. 5.2's state. Sum rule: the
// sum of the four exponents equals the mean divergence <tr J> to the integration error, which
// over N = 2000 QR steps of 5 s at rtol 1e-9 is below N * 4 * 1e-8 / T = 8e-9 / s (a relative
// error of 1e-8 in each of the 4 vectors per step): 1e-7 holds it with margin. Energy
// conservation gives two zero exponents (along the flow, across the energy levels): their
// finite-time estimates are O(log(stretching of a neutral direction) / T); 20 / T bounds the
// ones seen (the text's own "2.02e-5" is one of these at T = 4000 s). The energy is conserved
// along the way to rtol.
TEST(Lyapunov, PassiveRotorSumRuleAndTwoZeroExponents) {
  const auto model = models::MakeModel("passive_rotor");
  analysis::LyapunovOptions o;
  o.transient = 2000.0;
  o.duration = 1e4;
  o.qr_interval = 5.0;
  o.integrator.rtol = 1e-9;
  o.integrator.atol = 1e-12;
  const auto x0 = model->DefaultInitialState();
  const auto r = analysis::LyapunovSpectrum(*model, x0, o);
  EXPECT_EQ(r.coordinates, (std::vector<int>{3, 4, 5, 6}));  // delta, u, Omega, omega
  ASSERT_EQ(r.exponents.size(), 4u);
  EXPECT_NEAR(r.sum, r.mean_divergence, 1e-7);
  EXPECT_NEAR(r.exponents[1], 0.0, 20.0 / o.duration);
  EXPECT_NEAR(r.exponents[2], 0.0, 20.0 / o.duration);
  EXPECT_NEAR(model->Energy(r.x_end.data()), model->Energy(x0.data()),
              1e-6 * model->Energy(x0.data()));
  for (size_t j = 1; j < r.exponents.size(); ++j) EXPECT_GE(r.exponents[j - 1], r.exponents[j]);
}

TEST(Lyapunov, RejectsBadOptions) {
  const LinearSystem system;
  const std::vector<double> x0(4, 0.0);
  analysis::LyapunovOptions o;
  o.qr_interval = 0.0;
  EXPECT_THROW(analysis::LyapunovSpectrum(system, x0, o), models::ParameterError);
  o = {};
  o.coordinates = {0, 0};
  EXPECT_THROW(analysis::LyapunovSpectrum(system, x0, o), models::ParameterError);
  o = {};
  o.count = 5;
  EXPECT_THROW(analysis::LyapunovSpectrum(system, x0, o), models::ParameterError);
  EXPECT_THROW(analysis::LyapunovSpectrum(system, {0.0}, {}), models::ParameterError);
}

// The default subsystem (all but x, y, theta) is closed for every catalogue model: the rows of
// the velocities and the shape have zero columns for the pose (SE(2) invariance), exactly up to
// the AutoDiff sums' round-off (1e-12), on both evaluation paths.
TEST(Lyapunov, DefaultSubsystemIsClosedForEveryModel) {
  for (const auto& info : models::Catalogue())
    for (const auto path : {models::EvalPath::kClosedForm, models::EvalPath::kEngine}) {
      const auto model = models::MakeModel(info.id, {}, path);
      const int n = model->nx();
      std::vector<double> x = model->DefaultInitialState(), jac(n * n);
      for (int i = model->nq(); i < n; ++i) x[i] += 0.3 + 0.1 * i;
      x[2] = 0.7;
      ASSERT_TRUE(model->StateJacobian(x.data(), 0.0, jac.data(), nullptr));
      for (int i = 3; i < n; ++i)
        for (int j = 0; j < 3; ++j)
          EXPECT_NEAR(jac[i + n * j], 0.0, 1e-12) << info.id << " row " << i << " col " << j;
    }
}

// A subsystem that is not closed is refused: the Chaplygin sleigh's x depends on theta.
TEST(Lyapunov, RefusesAnOpenSubsystem) {
  const auto model = models::MakeModel("chaplygin");
  analysis::LyapunovOptions o;
  o.transient = 0.0;
  o.duration = 1.0;
  o.coordinates = {0, 3, 4};
  EXPECT_THROW(analysis::LyapunovSpectrum(*model, model->DefaultInitialState(), o),
               std::runtime_error);
}

}  // namespace
}  // namespace sleigh
