// Continuation with known answers (analysis/continuation.h): the Hopf point of the elastic rotor
// sleigh's line motion (case 1, Sec. 6.2) at 2 eps^2 = 1, the fold of its circles (case 9,
// Sec. 6.3) in the energy, derived below, and the viscous sleigh's circles in the torque.
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/analysis/continuation.h"

namespace sleigh {
namespace {

using analysis::Branch;
using analysis::ContinuationOptions;
using analysis::ContinuationSetup;

std::vector<double> Seed(const std::string& id, const models::ParamMap& params,
                         const models::ParamMap& entries) {
  const auto model = models::MakeModel(id, params);
  std::vector<double> x(model->nx(), 0.0);
  for (const auto& [name, value] : entries) x[model->IndexOf(name)] = value;
  return x;
}

std::vector<analysis::BranchEvent> Events(const Branch& b, const std::string& kind) {
  std::vector<analysis::BranchEvent> out;
  for (const auto& e : b.events)
    if (e.kind == kind) out.push_back(e);
  return out;
}

// Case 1 (k1 = 1, k2 = 0, K = l = m = 1): the line family u = sqrt(2 E / m), delta = omega = 0
// (6.5). At delta = 0 the u equation decouples and D f_R has the characteristic polynomial
// l^3 + a1 l^2 + b2 l + (a1 b2 - a2 b1) (tests/models/elastic_rotor_test.cc derives it);
// Routh-Hurwitz puts the Hopf point at a2 b1 = 0, which with the scaling (6.7) is 2 eps^2 - 1 = 0,
// independent of E and k1 > 0. The tool must find it by continuation in eps at fixed E (the
// parameter derivative is a central difference, the state Jacobian AutoDiff) and bisection to
// 1e-6: |eps_H - 1/sqrt(2)| <= 1e-6 (plus Newton's 1e-11, negligible).
TEST(Continuation, ElasticRotorCase1HopfAtOneOverSqrtTwo) {
  for (double E : {1.0, 1000.0}) {
    ContinuationSetup setup;
    setup.model_id = "elastic_rotor";
    setup.params = {{"k1", 1.0}, {"k2", 0.0}};
    setup.problem.energy = E;
    setup.parameter = "eps";
    ContinuationOptions options;
    options.start = 0.3;
    options.end = 0.9;
    const Branch b = analysis::Continue(
        setup, Seed("elastic_rotor", {{"eps", 0.3}}, {{"u", std::sqrt(2.0 * E)}}), options);
    ASSERT_TRUE(b.completed) << b.message;
    const auto hopf = Events(b, "hopf");
    ASSERT_EQ(hopf.size(), 1u) << "E " << E;
    EXPECT_NEAR(hopf[0].p, 1.0 / std::sqrt(2.0), 1e-6) << "E " << E;
    EXPECT_LE(hopf[0].bracket, 1e-6);
    EXPECT_GT(hopf[0].frequency, 0.0);
    // the line itself: u = sqrt(2 E / m) all along
    for (const auto& point : b.points)
      EXPECT_NEAR(point.eq.x[4], std::sqrt(2.0 * E), 1e-8 * std::sqrt(E));
    // stable before, unstable after
    EXPECT_EQ(b.points.front().eq.spectrum.stability, "stable");
    EXPECT_EQ(b.points.back().eq.spectrum.stability, "unstable");
    EXPECT_TRUE(Events(b, "fold").empty());
  }
}

// Case 9 (k1 = -7, k2 = 1, eps = 0.35): circles have omega2 = 0 and cos(delta*) = -m b / (m_r a)
// with delta* fixed by the geometry. With kappa = m_r a sin(delta*) and c = V'(delta*) =
// 2 k1 delta* + 4 k2 delta*^3, (6.8) gives u = c / (m b w) + kappa w / m, and the energy on the
// branch is E(X) = 1/2 (alpha / X + beta X) + V(delta*), X = w^2, alpha = c^2 / (m b^2),
// beta = M_22(delta*) - kappa^2 / m > 0 (a Schur complement of the locked inertia). E(X) has one
// minimum, at X = sqrt(alpha / beta): below E_fold = sqrt(alpha beta) + V(delta*) no circle
// exists, above it two (the text's xi_1 with the larger omega1, xi_2). Continuing xi_1 down in E
// must turn at E_fold (bisection along the arclength: 1e-6 in E) and come back up as xi_2.
TEST(Continuation, ElasticRotorCircleFoldInTheEnergy) {
  const double eps = 0.35, k1 = -7.0, k2 = 1.0;
  const double m = 1.0, m_r = 1.0 - eps, a = 1.0 - eps, b = eps;
  const double I_c = eps * b * b, I_r = m_r * a * a;  // K = 1
  const double d = std::acos(-m * b / (m_r * a)), s = std::sin(d);
  const double kappa = m_r * a * s, c = 2.0 * k1 * d + 4.0 * k2 * d * d * d;
  const double M22 = I_c + m * b * b + I_r + m_r * a * a + 2.0 * m_r * a * b * std::cos(d);
  const double alpha = c * c / (m * b * b), beta = M22 - kappa * kappa / m;
  const double V = k1 * d * d + k2 * d * d * d * d;
  const double E_fold = std::sqrt(alpha * beta) + V;
  const double X_fold = std::sqrt(alpha / beta);

  ContinuationSetup setup;
  setup.model_id = "elastic_rotor";
  setup.params = {{"eps", eps}, {"k1", k1}, {"k2", k2}};
  setup.parameter = "E";
  ContinuationOptions options;
  options.start = 150.0;
  options.end = 20.0;
  options.step = 0.5;
  options.max_step = 5.0;
  // xi_1 at E = 150: the larger root X of E(X) = 150, from which u.
  const double K = 2.0 * (150.0 - V);
  const double X1 = (K + std::sqrt(K * K - 4.0 * alpha * beta)) / (2.0 * beta);
  const double w1 = std::sqrt(X1), u1 = c / (m * b * w1) + kappa * w1 / m;
  const Branch br = analysis::Continue(
      setup, Seed("elastic_rotor", setup.params, {{"delta", d}, {"u", u1}, {"omega1", w1}}),
      options);
  ASSERT_FALSE(br.points.empty()) << br.message;
  const auto folds = Events(br, "fold");
  ASSERT_EQ(folds.size(), 1u) << br.message;
  EXPECT_NEAR(folds[0].p, E_fold, 1e-6);
  EXPECT_NEAR(folds[0].eq.x[5] * folds[0].eq.x[5], X_fold, 1e-4 * X_fold);  // omega1^2 at the turn
  EXPECT_NEAR(std::cos(folds[0].eq.x[3]), -m * b / (m_r * a), 1e-9);
  // After the turn the branch (xi_2) climbs back and leaves the range at its top, 150.
  EXPECT_NEAR(br.points.back().p, 150.0, 1e-9);
  EXPECT_LT(br.points.back().eq.x[5], w1);
}

// Viscous sleigh: the circle under a constant torque, w^3 = tau c / (m^2 b^2)
// (equilibrium_test.cc), followed in tau by natural continuation; no event on the way.
TEST(Continuation, ViscousCircleInTheTorqueNatural) {
  ContinuationSetup setup;
  setup.model_id = "viscous";
  setup.parameter = "tau";
  ContinuationOptions options;
  options.start = 0.5;
  options.end = 3.0;
  options.step = 0.1;
  options.max_step = 0.1;
  options.arclength = false;
  const Branch b =
      analysis::Continue(setup, Seed("viscous", {}, {{"u", 1.0}, {"omega", 0.6}}), options);
  ASSERT_TRUE(b.completed) << b.message;
  EXPECT_GE(b.points.size(), 26u);
  for (const auto& point : b.points) {
    const double w = std::cbrt(point.p * 0.5);
    EXPECT_NEAR(point.eq.x[4], w, 1e-9) << point.p;
    EXPECT_NEAR(point.eq.x[3], 2.0 * w * w, 1e-9) << point.p;
    EXPECT_EQ(point.eq.spectrum.stability, "stable");
  }
  EXPECT_TRUE(b.events.empty());
  EXPECT_NEAR(b.points.back().p, 3.0, 1e-12);
}

// Case 7 (k1 = -7, k2 = 1, E = 1, delta = sqrt(7/2)): tests/models/elastic_rotor_test.cc finds a
// real eigenvalue crossing zero at eps = 0.192646 and the Hopf point at 0.863884 with a
// finite-difference D f_R in the text's coordinates. The continuation tool (AutoDiff, the
// restriction to the level) must find the same two events, to the 1e-5 that test allows.
TEST(Continuation, ElasticRotorCase7AgreesWithTheDirectComputation) {
  ContinuationSetup setup;
  setup.model_id = "elastic_rotor";
  setup.params = {{"k1", -7.0}, {"k2", 1.0}};
  setup.problem.energy = 1.0;
  setup.parameter = "eps";
  ContinuationOptions options;
  options.start = 0.1;
  options.end = 0.95;
  const double d = std::sqrt(3.5), V = -7.0 * 3.5 + 3.5 * 3.5;
  const Branch b = analysis::Continue(
      setup,
      Seed("elastic_rotor", {{"eps", 0.1}}, {{"delta", d}, {"u", std::sqrt(2.0 * (1.0 - V))}}),
      options);
  ASSERT_TRUE(b.completed) << b.message;
  const auto branch = Events(b, "branch_point");
  const auto hopf = Events(b, "hopf");
  ASSERT_EQ(branch.size(), 1u);
  ASSERT_EQ(hopf.size(), 1u);
  EXPECT_NEAR(branch[0].p, 0.192646, 1e-5);
  EXPECT_NEAR(hopf[0].p, 0.863884, 1e-5);
  EXPECT_EQ(b.points.front().eq.spectrum.type, "saddle (1 unstable)");
}

TEST(Continuation, RejectsBadSetups) {
  ContinuationSetup setup;
  setup.model_id = "viscous";
  setup.parameter = "frobnicate";
  ContinuationOptions options;
  const auto seed = Seed("viscous", {}, {});
  EXPECT_THROW(analysis::Continue(setup, seed, options), models::ParameterError);
  setup.parameter = "c";
  options.end = options.start;
  EXPECT_THROW(analysis::Continue(setup, seed, options), models::ParameterError);
  setup.model_id = "chaplygin";
  setup.parameter = "tau";
  options.end = 1.0;
  EXPECT_THROW(analysis::Continue(setup, Seed("chaplygin", {}, {}), options),
               models::ParameterError);
}

}  // namespace
}  // namespace sleigh
