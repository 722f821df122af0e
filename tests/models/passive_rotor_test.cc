// Passive unbalanced rotor, Ch. 5: energy conservation over the long chaotic run of Fig. 5.2, the
// trap in the printed (5.2), our reading of K in (5.5)-(5.8), and the two parameter sets.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "numerics.h"
#include "simulation.h"
#include "sleigh/models/passive_rotor.h"

namespace sleigh {
namespace {

using models::PassiveRotorParams;
using models::PassiveRotorSystem;
using testing::ExpectRejected;

constexpr int kU = 4, kOmega = 5, kRotor = 6, kDelta = 3;  // indices in x

// Locked inertia (5.3) and its derivative in delta.
Eigen::Matrix3d LockedInertia(const PassiveRotorParams& p, double d, bool derivative = false) {
  const double m = p.m_c + p.m_r, ra = p.m_r * p.a;
  const double s = derivative ? std::cos(d) : std::sin(d);
  const double c = derivative ? -std::sin(d) : std::cos(d);
  Eigen::Matrix3d I;
  I << (derivative ? 0.0 : m), 0.0, ra * s,                         //
      0.0, derivative ? 0.0 : p.I_c + m * p.b * p.b, ra * p.b * c,  //
      ra * s, ra * p.b * c, derivative ? 0.0 : p.I_r + ra * p.a;
  return I;
}

// dE/dt of E = 1/2 v^T I(delta) v along v_dot = I^-1 g: v^T g + 1/2 v^T I'(delta) v delta_dot.
double EnergyRate(const PassiveRotorParams& p, double d, const Eigen::Vector3d& v,
                  const Eigen::Vector3d& g) {
  return v.dot(g) + 0.5 * v.dot(LockedInertia(p, d, true) * v) * (v(1) - v(2));
}

// The right-hand side (5.2) exactly as printed.
Eigen::Vector3d PrintedRhs52(const PassiveRotorParams& p, double d, const Eigen::Vector3d& v) {
  const double u = v(0), Om = v(1), om = v(2), ra = p.m_r * p.a;
  return {p.m_c * p.b * Om * Om + ra * om * om * std::cos(d),
          -p.m_c * p.b * u * Om - ra * p.b * om * om * std::sin(d), -ra * u * om * std::cos(d)};
}

TEST(PassiveRotor, EnergyIsConservedOverTheLongRunOfFig52) {
  const auto model = models::MakeModel("passive_rotor", {{"eps", 0.1}});
  const std::vector<double> x0 = model->DefaultInitialState();
  ASSERT_EQ(x0[kU], 0.0);
  ASSERT_EQ(x0[kOmega], 0.1);
  ASSERT_EQ(x0[kRotor], 1.0);
  const auto traj = testing::Simulate(*model, x0, 2e4, 50.0, testing::NoTorque, testing::Tight());
  ASSERT_EQ(traj.size(), 401u);
  const double e0 = model->Energy(x0.data());
  double worst = 0.0;
  for (const auto& s : traj) worst = std::max(worst, std::abs(model->Energy(s.x.data()) - e0) / e0);
  // CVODE Adams at rtol 1e-12 over ~2e5 steps: the energy error is a sum of local errors of
  // order 1e-12 each, far below the 1e-6 asked for; the printed (5.2) drifts by O(1) here.
  EXPECT_LT(worst, 1e-6);
  // Measured: about 3e-10. A tighter bound documents that the closed form is exactly conservative.
  EXPECT_LT(worst, 1e-8);

  // The text's second stage: energy moves from the sleigh into the rotor. Initially the term
  // 1/2 (I_r + m_r a^2) omega^2 holds 0.0006 / 0.0071 = 8 % of E; on the attractor (t > 1e4)
  // the rotor spins at about 3.5 rad/s and holds most of it.
  const auto p = PassiveRotorSystem::FromScaled({});
  double rotor_share = 0.0;
  int n = 0;
  for (const auto& s : traj) {
    if (s.t < 1e4) continue;
    rotor_share += 0.5 * (p.I_r + p.m_r * p.a * p.a) * s.x[kRotor] * s.x[kRotor] / e0;
    ++n;
  }
  rotor_share /= n;
  EXPECT_GT(rotor_share, 0.7) << "mean share of the energy in the rotor's spin for t > 1e4";
}

// The first transient stage (Sec. 5.2). At leading order the sleigh is a Chaplygin sleigh
// (5.12), (5.15): Omega_0 decays, u_0 settles. The O(eps^2) terms then make u and Omega oscillate
// at the rotor's rate: (5.21) gives u_2 an amplitude b K^2 omega_0, (5.25) gives Omega_2 the
// amplitude omega_0^2 / (K^2 sqrt(omega_0^2 + u_0^2 / (b^2 K^4))) (the text's 0.892).
TEST(PassiveRotor, FirstTransientMatchesThePerturbationAnalysis) {
  const auto model = models::MakeModel("passive_rotor");
  const double eps = 0.1, b = 1.0, K2 = 1.1;
  const auto traj = testing::Simulate(*model, model->DefaultInitialState(), 150.0, 0.05,
                                      testing::NoTorque, testing::Tight());
  double u_min = 1e9, u_max = -1e9, u_mean = 0.0, Om_max = 0.0, om_mean = 0.0;
  int n = 0;
  for (const auto& s : traj) {
    if (s.t < 50.0) continue;  // after the Chaplygin transient, exp(-u_0 t / (b K^2)) ~ 1e-2
    u_min = std::min(u_min, s.x[kU]);
    u_max = std::max(u_max, s.x[kU]);
    u_mean += s.x[kU];
    Om_max = std::max(Om_max, std::abs(s.x[kOmega]));
    om_mean += s.x[kRotor];
    ++n;
  }
  u_mean /= n;
  om_mean /= n;
  const double u_amplitude = eps * eps * b * K2 * om_mean;  // (5.21)
  const double Om_amplitude =
      eps * eps * om_mean * om_mean /
      (K2 * std::sqrt(om_mean * om_mean + u_mean * u_mean / (b * b * K2 * K2)));  // (5.25)
  // The expansions drop O(eps^3) = 10 % of these amplitudes and the slow growth of omega
  // (1.00 -> 1.07 over the window); measured: 0.0104 vs 0.0112 and 0.0097 vs 0.0093.
  EXPECT_NEAR(0.5 * (u_max - u_min), u_amplitude, 0.15 * u_amplitude);
  EXPECT_NEAR(Om_max, Om_amplitude, 0.15 * Om_amplitude);
  EXPECT_GT(u_min, 0.0);  // moving forward, as the leading-order Chaplygin sleigh
}

TEST(PassiveRotor, PrintedRhs52DoesNotConserveEnergyButOursDoes) {
  const PassiveRotorParams p;  // defaults: eps = 0.1
  const auto model = models::MakeModel("passive_rotor");
  std::mt19937 rng(52);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-2.0, 2.0);
  double worst_printed = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double d = angle(rng);
    const Eigen::Vector3d v(rate(rng), rate(rng), rate(rng));
    const double x[7] = {0.0, 0.0, angle(rng), d, v(0), v(1), v(2)};
    double xdot[7];
    ASSERT_TRUE(model->Derivatives(x, 0.0, xdot, nullptr));
    const Eigen::Vector3d ours = LockedInertia(p, d) * Eigen::Vector3d(xdot[4], xdot[5], xdot[6]);
    // Our g: dE/dt vanishes identically; round-off of a few products of O(1) terms remains.
    EXPECT_NEAR(EnergyRate(p, d, v, ours), 0.0, 1e-13) << "state " << i;
    worst_printed = std::max(worst_printed, std::abs(EnergyRate(p, d, v, PrintedRhs52(p, d, v))));
  }
  // (5.2) as printed: dE/dt = -m_r a omega (b Omega^2 sin d + u (omega - Omega) cos d), i.e.
  // m_r a = 0.01 times O(10) at such states.
  EXPECT_GT(worst_printed, 1e-2);
}

// (5.6)-(5.7) as printed equal our Omega_dot, omega_dot under the reading of K in the header
// (K^2 = 1 + I_c/(m b^2), I_r = (K^2 - 1 + eps) m_r a^2); (5.5) does not equal our u_dot.
TEST(PassiveRotor, Printed56And57HoldUnderOurReadingOfK) {
  std::mt19937 rng(56);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-2.0, 2.0);
  for (const auto& [eps, K, b] :
       {std::tuple{0.1, std::sqrt(1.1), 1.0}, std::tuple{0.3, 1.4, 0.7}}) {
    const auto model = models::MakeModel("passive_rotor", {{"eps", eps}, {"K", K}, {"b", b}});
    double worst_55 = 0.0;
    for (int i = 0; i < 50; ++i) {
      const double d = angle(rng), u = rate(rng), Om = rate(rng), om = rate(rng);
      const double x[7] = {0.0, 0.0, 0.0, d, u, Om, om};
      double xdot[7];
      ASSERT_TRUE(model->Derivatives(x, 0.0, xdot, nullptr));
      const double K2 = K * K, s = std::sin(d), c = std::cos(d);
      const double den = eps * (K2 - 1.0) * c * c + K2 * K2;
      const double common = eps * eps * b * om * om * s + u * Om;
      const double Om_dot = -K2 * common / (b * den);                    // (5.6)
      const double om_dot = -(K2 - 1.0) * c * common / (eps * b * den);  // (5.7)
      const double u_dot = (K2 * K2 * b * Om * Om +                      // (5.5)
                            eps * (K2 - 1.0) * (b * Om * Om * c * c + u * Om * s * c) +
                            b * om * om * eps * (eps * (K2 - 1.0) + K2) * c) /
                           den;
      // Both sides are a few dozen flops on O(1) numbers (1/eps = 10 amplifies (5.7)).
      EXPECT_NEAR(xdot[kOmega], Om_dot, 1e-12) << "(5.6), eps " << eps << " state " << i;
      EXPECT_NEAR(xdot[kRotor], om_dot, 1e-11) << "(5.7), eps " << eps << " state " << i;
      EXPECT_NEAR(xdot[kDelta], Om - om, 1e-15) << "(5.8)";
      worst_55 = std::max(worst_55, std::abs(xdot[kU] - u_dot));
    }
    EXPECT_GT(worst_55, 1e-2) << "(5.5) unexpectedly agrees, eps " << eps;
  }
}

TEST(PassiveRotor, Fig52InitialEnergy) {
  const auto model = models::MakeModel("passive_rotor");
  const std::vector<double> x0 = model->DefaultInitialState();
  // 1/2 (I_c + m b^2) Omega^2 + m_r a b Omega omega + 1/2 (I_r + m_r a^2) omega^2 with the
  // defaults = 0.0055 + 0.001 + 0.0006. The caption of Fig. 5.2 says 0.1127 (see the header).
  EXPECT_NEAR(model->Energy(x0.data()), 0.0071, 1e-12);
}

TEST(PassiveRotor, ScaledAndPhysicalParameterSets) {
  // The physical defaults are the scaled defaults (eps = 0.1, K^2 = 1.1, m = b = 1).
  const PassiveRotorParams from_scaled = PassiveRotorSystem::FromScaled({});
  const PassiveRotorParams defaults;
  const auto& table = PassiveRotorSystem::Table();
  for (const auto& f : table.fields())
    EXPECT_NEAR(from_scaled.*(f.member), defaults.*(f.member), 1e-15) << f.name;

  const auto scaled = models::MakeModel("passive_rotor", {{"eps", 0.2}, {"K", 1.5}, {"b", 2.0}});
  const models::ParamMap p = scaled->Params();
  EXPECT_DOUBLE_EQ(p.at("m_r"), 0.2);
  EXPECT_DOUBLE_EQ(p.at("m_c"), 0.8);
  EXPECT_DOUBLE_EQ(p.at("a"), 0.4);
  EXPECT_DOUBLE_EQ(p.at("b"), 2.0);
  EXPECT_DOUBLE_EQ(p.at("I_c"), 1.25 * 4.0);
  EXPECT_DOUBLE_EQ(p.at("I_r"), (1.25 + 0.2) * 0.2 * 0.16);

  // "b" alone belongs to both sets and is taken as physical: nothing else changes.
  const models::ParamMap b_only = models::MakeModel("passive_rotor", {{"b", 2.0}})->Params();
  EXPECT_DOUBLE_EQ(b_only.at("a"), 0.1);
  EXPECT_DOUBLE_EQ(b_only.at("b"), 2.0);

  const auto info = PassiveRotorSystem::Info();
  ASSERT_EQ(info.scaled_params.size(), 4u);
  EXPECT_EQ(info.scaled_params[0].name, "eps");
  EXPECT_FALSE(info.scaled_note.empty());
}

TEST(PassiveRotor, RejectsBadParametersByName) {
  auto make = [](models::ParamMap p) { return [p] { models::MakeModel("passive_rotor", p); }; };
  ExpectRejected(make({{"m_c", -0.1}}), "m_c");
  ExpectRejected(make({{"m_r", NAN}}), "m_r");
  ExpectRejected(make({{"I_c", -1.0}}), "I_c");
  ExpectRejected(make({{"I_r", -1e-3}}), "I_r");
  ExpectRejected(make({{"a", -0.1}}), "a");
  ExpectRejected(make({{"b", INFINITY}}), "b");
  ExpectRejected(make({{"m_c", 0.0}, {"m_r", 0.0}}), "m_c");
  // A massless point rotor has no inertia about the hinge: the omega equation is singular.
  ExpectRejected(make({{"I_r", 0.0}, {"m_r", 0.0}}), "I_r");
  ExpectRejected(make({{"I_c", 0.0}, {"b", 0.0}}), "I_c");
  ExpectRejected(make({{"eps", 1.0}}), "eps");
  ExpectRejected(make({{"eps", 0.0}}), "eps");
  ExpectRejected(make({{"K", 0.9}}), "K");
  ExpectRejected(make({{"m", -1.0}}), "m");
  ExpectRejected(make({{"eps", 0.1}, {"m_c", 0.5}}), "m_c");  // mixing the sets
  ExpectRejected(make({{"K", 1.1}, {"a", 0.5}}), "a");
  ExpectRejected(make({{"mass", 1.0}}), "mass");
}

}  // namespace
}  // namespace sleigh
