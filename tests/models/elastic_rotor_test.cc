// Elastic rotor, Ch. 6: energy, the equilibrium family (6.5), the Hopf bifurcation of case 1 at
// eps = 1/sqrt(2) (Sec. 6.2, Fig. 6.2a), the spring minima trap and case 7, the parameter sets.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "numerics.h"
#include "simulation.h"
#include "sleigh/models/elastic_rotor.h"

namespace sleigh {
namespace {

using models::ElasticRotorSystem;
using testing::ExpectRejected;

constexpr int kDelta = 3, kU = 4, kW1 = 5, kW2 = 6;  // indices in x

// The energy-restricted system f_R of (6.6) on the level set E: coordinates (omega1, omega2,
// delta), u eliminated with the positive root of (6.4) (u > 0: cases 1 and 7).
struct RestrictedSystem {
  const models::Model& model;
  double E;

  // E(u) = a0 + a1 u + a2 u^2 at fixed (omega1, omega2, delta); the coefficients from three
  // energy evaluations are exact up to round-off since E is quadratic in u.
  double U(double w1, double w2, double d) const {
    double x[7] = {0.0, 0.0, 0.0, d, 0.0, w1, w2};
    const double a0 = model.Energy(x);
    x[kU] = 1.0;
    const double ep = model.Energy(x);
    x[kU] = -1.0;
    const double em = model.Energy(x);
    const double a1 = 0.5 * (ep - em), a2 = 0.5 * (ep + em) - a0;
    return (-a1 + std::sqrt(a1 * a1 - 4.0 * a2 * (a0 - E))) / (2.0 * a2);
  }
  Eigen::Vector3d F(const Eigen::Vector3d& y) const {
    const double x[7] = {0.0, 0.0, 0.0, y(2), U(y(0), y(1), y(2)), y(0), y(1)};
    double xdot[7];
    model.Derivatives(x, 0.0, xdot, nullptr);
    return {xdot[kW1], xdot[kW2], xdot[kDelta]};
  }
  // Central differences, step 1e-6: truncation O(1e-12), round-off O(1e-10) on O(1) entries.
  Eigen::Matrix3d Jacobian(const Eigen::Vector3d& y) const {
    Eigen::Matrix3d J;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d a = y, b = y;
      a(k) += h;
      b(k) -= h;
      J.col(k) = (F(a) - F(b)) / (2.0 * h);
    }
    return J;
  }
};

std::unique_ptr<models::Model> Scaled(double eps, double k1, double k2) {
  return models::MakeModel("elastic_rotor", {{"eps", eps}, {"k1", k1}, {"k2", k2}});
}

// Eigenvalues of D f_R at the straight-line fixed point (omega1 = omega2 = 0, delta = d_e),
// sorted: the complex pair (if any) first.
Eigen::Vector3cd LineEigenvalues(double eps, double k1, double k2, double E, double d_e) {
  const auto model = Scaled(eps, k1, k2);
  const RestrictedSystem f{*model, E};
  Eigen::Vector3cd ev =
      Eigen::EigenSolver<Eigen::Matrix3d>(f.Jacobian({0.0, 0.0, d_e})).eigenvalues();
  std::sort(ev.data(), ev.data() + 3,
            [](auto a, auto b) { return std::abs(a.imag()) > std::abs(b.imag()); });
  return ev;
}

// Real part of the complex pair (NaN if all three eigenvalues are real).
double PairRealPart(double eps, double k1, double k2, double E, double d_e) {
  const Eigen::Vector3cd ev = LineEigenvalues(eps, k1, k2, E, d_e);
  return std::abs(ev(0).imag()) > 1e-9 ? ev(0).real() : NAN;
}

// Bisection for a sign change of g in [lo, hi] down to 1e-10.
template <class G>
double Bisect(G g, double lo, double hi) {
  const double g_lo = g(lo);
  EXPECT_LT(g_lo * g(hi), 0.0) << "no sign change in [" << lo << ", " << hi << "]";
  while (hi - lo > 1e-10) {
    const double mid = 0.5 * (lo + hi);
    ((g(mid) < 0.0) == (g_lo < 0.0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ElasticRotor, EnergyIsConservedWithoutDissipationAndTorque) {
  // eps = 0.8 is past the Hopf point: the sleigh keeps oscillating instead of settling.
  const auto model = models::MakeModel("elastic_rotor", {{"eps", 0.8}, {"k2", 0.5}});
  const auto traj = testing::Simulate(*model, model->DefaultInitialState(), 500.0, 5.0,
                                      testing::NoTorque, testing::Tight());
  const double e0 = model->Energy(traj.front().x.data());
  double worst = 0.0, w2_late = 0.0;
  for (const auto& s : traj) {
    worst = std::max(worst, std::abs(model->Energy(s.x.data()) - e0));
    if (s.t > 400.0) w2_late = std::max(w2_late, std::abs(s.x[kW2]));
  }
  // The state is integrated with rtol 1e-12, atol 1e-14: each of the ~1e5 steps errs by about
  // 1e-12 |x| (|x| ~ 10 here: the rotor spins at ~10 rad/s), and E is a smooth function of x with
  // |grad E| ~ 1, so the energy may drift by at most ~1e5 * 1e-11 = 1e-6 if the local errors added
  // up coherently; they mostly do not. Measured: ~1e-10.
  EXPECT_LT(worst / e0, 1e-8);
  EXPECT_GT(w2_late, 0.1) << "the run should still be moving (not a trivial check)";
}

TEST(ElasticRotor, EnergyBalanceWithDissipationAndTorque) {
  // dE/dt = tau omega2 - (c_u u^2 + c_omega omega1^2 + c_delta omega2^2): the input power minus
  // twice the Rayleigh function, for both evaluation paths.
  const models::ParamMap params{
      {"k1", -1.0}, {"k2", 0.7}, {"c_u", 0.3}, {"c_omega", 0.2}, {"c_delta", 0.1}};
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  for (auto path : {models::EvalPath::kClosedForm, models::EvalPath::kEngine}) {
    const auto model = models::MakeModel("elastic_rotor", params, path);
    for (int i = 0; i < 50; ++i) {
      const std::vector<double> x{d(rng), d(rng), d(rng), d(rng), d(rng), d(rng), d(rng)};
      const double tau = d(rng);
      const double u = x[kU], w1 = x[kW1], w2 = x[kW2];
      const double expected = tau * w2 - (0.3 * u * u + 0.2 * w1 * w1 + 0.1 * w2 * w2);
      EXPECT_NEAR(model->InputPower(x.data(), tau), tau * w2, 1e-14);
      // Central differences of E (see numerics.h): ~1e-9 on these O(10) rates.
      EXPECT_NEAR(testing::NumericalEnergyRate(*model, x, tau), expected, 1e-7) << "state " << i;
    }
  }
}

// (6.5): u = sqrt(2E/m), omega1 = omega2 = delta = 0 is a fixed point of the reduced equations
// for every E (a non-isolated family), heading anywhere.
TEST(ElasticRotor, StraightLineEquilibriumFamily65) {
  for (auto path : {models::EvalPath::kClosedForm, models::EvalPath::kEngine}) {
    const auto model = models::MakeModel("elastic_rotor", {{"k2", 0.3}}, path);
    for (double E : {1e-3, 1.0, 250.0}) {
      const double u = std::sqrt(2.0 * E / 1.0), theta = 0.3 * E;
      const double x[7] = {1.0, -2.0, theta, 0.0, u, 0.0, 0.0};
      double xdot[7], lambda = 1.0;
      ASSERT_TRUE(model->Derivatives(x, 0.0, xdot, &lambda));
      EXPECT_NEAR(model->Energy(x), E, 1e-12 * E);
      for (int i = kDelta; i < 7; ++i) EXPECT_EQ(xdot[i], 0.0) << "E " << E << " index " << i;
      EXPECT_NEAR(xdot[0], u * std::cos(theta), 1e-14 * u);
      EXPECT_NEAR(xdot[1], u * std::sin(theta), 1e-14 * u);
      EXPECT_EQ(xdot[2], 0.0);
      EXPECT_NEAR(lambda, 0.0, 1e-14 * u);  // no lateral acceleration on a straight line
    }
  }
}

// The default (Fig. 6.1 parameters, case 1 with eps = 0.3 < 1/sqrt(2)) converges to a straight
// line with u -> sqrt(2 E / m), omega1, omega2, delta -> 0.
TEST(ElasticRotor, Fig61ConvergesToAStraightLine) {
  const auto model = models::MakeModel("elastic_rotor");
  const auto traj = testing::Simulate(*model, model->DefaultInitialState(), 60.0, 1.0,
                                      testing::NoTorque, testing::Tight());
  const auto& end = traj.back().x;
  const double E = model->Energy(end.data());
  EXPECT_NEAR(E, 1.0, 1e-9);  // k1 delta(0)^2 = 1
  // The slowest eigenvalue of D f_R at eps = 0.3, E = 1 is about -1.07: exp(-1.07 * 60) ~ 1e-28.
  EXPECT_NEAR(end[kU], std::sqrt(2.0 * E), 1e-9);
  for (int i : {kDelta, kW1, kW2}) EXPECT_NEAR(end[i], 0.0, 1e-9) << i;
}

// Case 1 (k1 = 1, k2 = 0, K = 1, l = 1, m = 1): the complex pair of D f_R at the fixed point
// (6.5) crosses the imaginary axis once in (0, 1), at eps = 1/sqrt(2) (the text: "around 0.707",
// "varies by less than 1e-4 for E in (0, 1e6)").
// Why exactly 1/sqrt(2): at delta = 0 the u equation decouples and D f_R has the characteristic
// polynomial l^3 + a1 l^2 + b2 l + (a1 b2 - a2 b1) with a = u N (L, m_r a)^T, b = 2 k1 N e2,
// N = inverse of the (omega1, omega2) block of M_b(0), L = m_r a + m b. Routh-Hurwitz puts the
// Hopf point at a2 b1 = 0, independent of u (so of E) and of k1 > 0; with the scaling (6.7) and
// K = 1, a2 = 0 reduces to 2 eps^2 - 1 = 0.
TEST(ElasticRotor, Case1HopfBifurcationAtOneOverSqrtTwo) {
  const double k1 = 1.0, k2 = 0.0;
  auto sigma = [&](double E) {
    return [=](double eps) { return PairRealPart(eps, k1, k2, E, 0.0); };
  };
  // One crossing: stable (sigma < 0) below, unstable above, on a grid over (0, 1).
  for (double eps = 0.05; eps < 0.96; eps += 0.05) {
    const double s = sigma(1.0)(eps);
    ASSERT_FALSE(std::isnan(s)) << "no complex pair at eps " << eps;
    if (eps < 0.70) {
      EXPECT_LT(s, 0.0) << "eps " << eps;
    } else if (eps > 0.71) {
      EXPECT_GT(s, 0.0) << "eps " << eps;
    }
    // The third eigenvalue is real and negative: the fixed point is stable iff sigma < 0.
    const Eigen::Vector3cd ev = LineEigenvalues(eps, k1, k2, 1.0, 0.0);
    EXPECT_LT(ev(2).real(), 0.0);
    EXPECT_NEAR(ev(2).imag(), 0.0, 1e-12);
  }
  const double eps_hopf = Bisect(sigma(1.0), 0.65, 0.75);
  // Bisection to 1e-10; the finite-difference Jacobian moves the zero of sigma by ~1e-9
  // (d sigma / d eps ~ 0.25). The text's 0.707 is this to its three digits.
  EXPECT_NEAR(eps_hopf, 1.0 / std::sqrt(2.0), 1e-7);
  EXPECT_NEAR(eps_hopf, 0.707, 5e-4);
  for (double E : {1e-2, 100.0, 1e4}) {
    // Text: varies by less than 1e-4 over E; here by the numerical error only.
    EXPECT_NEAR(Bisect(sigma(E), 0.65, 0.75), eps_hopf, 1e-6) << "E " << E;
  }
}

// The full 4-D Jacobian at a member of the family (6.5) has eigenvalue 0 along the family plus
// the eigenvalues of the energy-restricted D f_R.
TEST(ElasticRotor, FullJacobianIsZeroPlusTheRestrictedOne) {
  const double eps = 0.5, E = 1.0;
  const auto model = Scaled(eps, 1.0, 0.0);
  const double u = std::sqrt(2.0 * E);
  Eigen::Vector4d xi(u, 0.0, 0.0, 0.0);  // (u, omega1, omega2, delta)
  auto f = [&](const Eigen::Vector4d& z) {
    const double x[7] = {0.0, 0.0, 0.0, z(3), z(0), z(1), z(2)};
    double xdot[7];
    model->Derivatives(x, 0.0, xdot, nullptr);
    return Eigen::Vector4d(xdot[kU], xdot[kW1], xdot[kW2], xdot[kDelta]);
  };
  Eigen::Matrix4d J;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d a = xi, b = xi;
    a(k) += 1e-6;
    b(k) -= 1e-6;
    J.col(k) = (f(a) - f(b)) / 2e-6;
  }
  Eigen::Vector4cd full = Eigen::EigenSolver<Eigen::Matrix4d>(J).eigenvalues();
  const Eigen::Vector3cd reduced = LineEigenvalues(eps, 1.0, 0.0, E, 0.0);
  std::sort(full.data(), full.data() + 4, [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  EXPECT_LT(std::abs(full(0)), 1e-8);  // the family direction (d/du of the fixed point)
  for (int i = 0; i < 3; ++i) {
    double best = 1e9;
    for (int k = 1; k < 4; ++k) best = std::min(best, std::abs(full(k) - reduced(i)));
    EXPECT_LT(best, 1e-6) << "restricted eigenvalue " << reduced(i);
  }
}

// Trap: for k1 < 0 < k2 the minima of k1 d^2 + k2 d^4 are at +-sqrt(-k1 / (2 k2)) (sqrt(7/2) for
// case 7), where the line motion settles; the text's +-sqrt(-k2/k1) = sqrt(1/7) is no fixed point.
TEST(ElasticRotor, BistableSpringMinimaAndCase7LineMotion) {
  const double k1 = -7.0, k2 = 1.0, d_e = std::sqrt(-k1 / (2.0 * k2));
  const auto model = Scaled(0.3, k1, k2);
  double xdot[7];
  const double at_minimum[7] = {0.0, 0.0, 0.0, d_e, 2.0, 0.0, 0.0};
  ASSERT_TRUE(model->Derivatives(at_minimum, 0.0, xdot, nullptr));
  for (int i = kDelta; i < 7; ++i) EXPECT_NEAR(xdot[i], 0.0, 1e-13) << i;
  const double printed[7] = {0.0, 0.0, 0.0, std::sqrt(-k2 / k1), 2.0, 0.0, 0.0};
  ASSERT_TRUE(model->Derivatives(printed, 0.0, xdot, nullptr));
  EXPECT_GT(std::abs(xdot[kW2]), 1.0);  // the spring torque -2 k1 d - 4 k2 d^3 = 4.7 there

  // From delta = 0.5, u = 1 the sleigh settles on a line in the well at +sqrt(7/2).
  std::vector<double> x0(7, 0.0);
  x0[kDelta] = 0.5;
  x0[kU] = 1.0;
  const auto traj = testing::Simulate(*model, x0, 60.0, 1.0, testing::NoTorque, testing::Tight());
  const auto& end = traj.back().x;
  EXPECT_NEAR(end[kDelta], d_e, 1e-8);
  EXPECT_NEAR(end[kW1], 0.0, 1e-8);
  const double E = model->Energy(x0.data()), V = k1 * d_e * d_e + k2 * std::pow(d_e, 4);
  EXPECT_NEAR(end[kU], std::sqrt(2.0 * (E - V)), 1e-8);  // (6.4) with omega1 = omega2 = 0
}

// Case 7 (k1 = -7, k2 = 1, K = 1, l = 1, m = 1, E = 1) at delta_e = sqrt(7/2). The text reports
// stability changes at eps ~ 0.349 (saddle -> stable node), 0.351 (node -> focus) and 0.698
// (Hopf). We do not reproduce them: D f_R has a complex pair for every eps in [0.05, 0.95]; one
// real eigenvalue crosses zero at eps = 0.1926 (rank-1 saddle -> stable focus) and the pair
// crosses the imaginary axis at eps = 0.8639 (Hopf). Both values are the same for the two
// readings of "E = 1": total energy (u_e = sqrt(2 (E - V(delta_e))) = sqrt(26.5)) or
// u_e = sqrt(2 E / m) as in (6.5) (total energy 1 + V(delta_e) = -11.25); like case 1 they do not
// depend on E. These are regression values of our model, not the text's.
TEST(ElasticRotor, Case7EigenvalueCrossings) {
  const double k1 = -7.0, k2 = 1.0, d_e = std::sqrt(3.5);
  double first[2] = {0.0, 0.0};
  for (double E : {1.0, -11.25}) {
    auto real_eigenvalue = [&](double eps) {
      return LineEigenvalues(eps, k1, k2, E, d_e)(2).real();
    };
    auto pair = [&](double eps) { return PairRealPart(eps, k1, k2, E, d_e); };
    for (double eps = 0.05; eps < 0.96; eps += 0.05) EXPECT_FALSE(std::isnan(pair(eps))) << eps;
    EXPECT_GT(real_eigenvalue(0.1), 0.0);  // saddle below the first crossing
    EXPECT_LT(pair(0.5), 0.0);             // stable focus in between
    const double eps_a = Bisect(real_eigenvalue, 0.05, 0.5);
    const double eps_h = Bisect(pair, 0.5, 0.95);
    // Bisection to 1e-10 plus finite-difference error: 1e-6 is ample for a regression value.
    EXPECT_NEAR(eps_a, 0.192646, 1e-5) << "E " << E;
    EXPECT_NEAR(eps_h, 0.863884, 1e-5) << "E " << E;
    if (E == 1.0) first[0] = eps_a, first[1] = eps_h;
    EXPECT_NEAR(eps_a, first[0], 1e-6);  // independent of E
    EXPECT_NEAR(eps_h, first[1], 1e-6);
  }
}

TEST(ElasticRotor, ScaledAndPhysicalParameterSets) {
  const models::ElasticRotorParams from_scaled = ElasticRotorSystem::FromScaled({});
  const models::ElasticRotorParams defaults;
  for (const auto& f : ElasticRotorSystem::Table().fields())
    EXPECT_NEAR(from_scaled.*(f.member), defaults.*(f.member), 1e-15) << f.name;
  // k1, k2 and the dissipation are shared by both sets.
  const models::ParamMap p =
      models::MakeModel("elastic_rotor",
                        {{"eps", 0.5}, {"K", 2.0}, {"l", 2.0}, {"k1", -3.0}, {"c_delta", 0.5}})
          ->Params();
  EXPECT_DOUBLE_EQ(p.at("m_c"), 0.5);
  EXPECT_DOUBLE_EQ(p.at("m_r"), 0.5);
  EXPECT_DOUBLE_EQ(p.at("b"), 1.0);
  EXPECT_DOUBLE_EQ(p.at("a"), 1.0);
  EXPECT_DOUBLE_EQ(p.at("I_c"), 2.0 * 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(p.at("I_r"), 2.0 * 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(p.at("k1"), -3.0);
  EXPECT_DOUBLE_EQ(p.at("c_delta"), 0.5);
}

TEST(ElasticRotor, RejectsBadParametersByName) {
  auto make = [](models::ParamMap p) { return [p] { models::MakeModel("elastic_rotor", p); }; };
  ExpectRejected(make({{"k2", -1.0}}), "k2");
  ExpectRejected(make({{"k1", NAN}}), "k1");
  ExpectRejected(make({{"c_u", -0.1}}), "c_u");
  ExpectRejected(make({{"c_omega", -0.1}}), "c_omega");
  ExpectRejected(make({{"c_delta", INFINITY}}), "c_delta");
  ExpectRejected(make({{"m_r", -1.0}}), "m_r");
  ExpectRejected(make({{"I_c", -1.0}}), "I_c");
  ExpectRejected(make({{"a", -0.7}}), "a");
  ExpectRejected(make({{"I_r", 0.0}, {"m_c", 0.0}}), "I_r");  // rotor inertia about C: zero
  ExpectRejected(make({{"eps", 1.0}}), "eps");
  ExpectRejected(make({{"eps", 0.3}, {"K", -1.0}}), "K");
  ExpectRejected(make({{"l", 0.0}}), "l");
  ExpectRejected(make({{"eps", 0.3}, {"b", 0.3}}), "b");  // mixing the sets
}

}  // namespace
}  // namespace sleigh
