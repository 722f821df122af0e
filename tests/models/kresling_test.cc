// Origami Kresling sleigh, Ch. 8.2: the pattern's two wells (8.14)-(8.15), conservation, the
// constraint force, run-time failure outside the pattern's range, and the Fig. 8.11 limit cycles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "numerics.h"
#include "simulation.h"
#include "sleigh/models/kresling.h"

namespace sleigh {
namespace {

using models::KreslingParams;
using models::KreslingSystem;
namespace kresling = models::kresling;

constexpr double kPi = 3.14159265358979323846;

KreslingParams Pattern(double p, double H) {
  KreslingParams k;  // n = 8, mu_i = 0.8
  k.p = p;
  k.H = H;
  return k;
}

// The smallest root of b(alpha) - b_g on [0, hi] by a sign scan and bisection (independent of
// the closed form alpha_e = 2 (1 - mu_i) gamma the model uses).
double FirstRoot(const KreslingParams& p, const kresling::Geometry& g, double hi) {
  auto f = [&](double a) { return kresling::Crease(p, g, a) - g.b_g; };
  constexpr int kGrid = 4000;
  for (int k = 0; k < kGrid; ++k) {
    double lo = hi * k / kGrid, up = hi * (k + 1) / kGrid;
    if ((f(lo) > 0.0) == (f(up) > 0.0)) continue;
    const bool rising = f(up) > 0.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + up);
      if (!(mid > lo && mid < up)) break;
      if ((f(mid) > 0.0) == rising) {
        up = mid;
      } else {
        lo = mid;
      }
    }
    return 0.5 * (lo + up);
  }
  return NAN;
}

// Fig. 8.7 (p = 30, H = 20) and the sleigh's segment of Figs. 8.11-8.13 (p = 7, H = 5).
class KreslingGeometry : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(KreslingGeometry, TwoWellsAtAlphaEAndAlphaCWithOneMaximumBetween) {
  const KreslingParams p = Pattern(GetParam().first, GetParam().second);
  const kresling::Geometry g = kresling::MakeGeometry(p);
  const double gamma = kPi / 2 - kPi / 8;
  EXPECT_NEAR(g.alpha_c, 2 * 0.8 * gamma, 1e-15);
  // alpha_c: l = H and the crease at its strain-free length (b_i^2 = 2 R^2 (1 - cos alpha_c)
  // holds for the printed d_i, b_i). Lengths O(10-60): agreement to ~1e-13 relative.
  EXPECT_NEAR(kresling::Length(p, g, g.alpha_c), p.H, 1e-12 * p.H);
  EXPECT_NEAR(kresling::Crease(p, g, g.alpha_c), g.b_g, 1e-12 * g.b_g);
  // alpha_e solves b = b_g and is the smallest root on [0, alpha_c).
  const double root = FirstRoot(p, g, g.alpha_c - 1e-6);
  EXPECT_NEAR(root, g.alpha_e, 1e-12);
  EXPECT_NEAR(kresling::Crease(p, g, g.alpha_e), g.b_g, 1e-12 * g.b_g);
  EXPECT_GT(g.alpha_e, 0.0);
  EXPECT_LT(g.alpha_e, g.alpha_c);
  // Normalized energy: zero at both wells, positive elsewhere, one maximum between them.
  EXPECT_LT(kresling::NormalizedEnergy(p, g, g.alpha_e), 1e-28);
  EXPECT_LT(kresling::NormalizedEnergy(p, g, g.alpha_c), 1e-28);
  constexpr int kGrid = 1000;
  int maxima = 0;
  double e_max = 0.0, l_prev = INFINITY;
  for (int k = 1; k < kGrid; ++k) {
    auto alpha = [&](int j) { return g.alpha_e + (g.alpha_c - g.alpha_e) * j / kGrid; };
    const double e0 = kresling::NormalizedEnergy(p, g, alpha(k - 1));
    const double e1 = kresling::NormalizedEnergy(p, g, alpha(k));
    const double e2 = kresling::NormalizedEnergy(p, g, alpha(k + 1));
    EXPECT_GT(e1, 0.0);
    if (e1 > e0 && e1 > e2) ++maxima;
    EXPECT_FALSE(e1 < e0 && e1 < e2) << "interior minimum at " << alpha(k);
    e_max = std::max(e_max, e1);
    // The segment shortens monotonically from extended to contracted.
    const double l = kresling::Length(p, g, alpha(k));
    EXPECT_LT(l, l_prev);
    l_prev = l;
  }
  EXPECT_EQ(maxima, 1);
  EXPECT_GT(e_max, 1e-3);  // measured 2.17e-3 (p = 30) and 2.11e-3 (p = 7)
  // Outside the wells the energy rises again: both are minima.
  for (double d : {-0.05, 0.05}) {
    EXPECT_GT(kresling::NormalizedEnergy(p, g, g.alpha_e + d), 1e-6);
    EXPECT_GT(kresling::NormalizedEnergy(p, g, g.alpha_c + d), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Figures, KreslingGeometry,
                         ::testing::Values(std::make_pair(30.0, 20.0), std::make_pair(7.0, 5.0)));

TEST(Kresling, UndampedUnforcedEnergyIsConserved) {
  const auto model = models::MakeModel("kresling", {{"c_u", 0.0}, {"c_k", 0.0}});
  auto x0 = model->DefaultInitialState();  // contracted well
  x0[4] = 0.5;
  x0[5] = 0.1;
  x0[6] = 0.5;
  const auto traj = testing::Simulate(*model, x0, 50.0, 0.5, testing::NoTorque, testing::Tight());
  ASSERT_EQ(traj.size(), 101u);
  const double e0 = model->Energy(x0.data());
  double worst = 0.0;
  for (const auto& s : traj) worst = std::max(worst, std::abs(model->Energy(s.x.data()) - e0) / e0);
  // rtol 1e-12 over ~1.5e4 steps (the segment oscillates at ~7 rad/s in a stiff well,
  // K = 5e4): measured 1.3e-9. The bound leaves a factor ~8 and still fails for any
  // non-conservative term of relative size 1e-8.
  EXPECT_LT(worst, 1e-8);
}

// dE/dt = tau B^T q_dot - 2 R on random states near the wells, by a central difference of
// E along the vector field (h = 1e-7: round-off eps E / h ~ 1e-7 dominates; measured worst
// 7e-7 relative on rates up to ~100; the bound 1e-5 catches a missing or mis-signed term).
TEST(Kresling, EnergyRateIsInputPowerMinusTwiceRayleigh) {
  const KreslingParams p;
  const auto model = models::MakeModel("kresling");
  const kresling::Geometry g = kresling::MakeGeometry(p);
  std::mt19937 rng(817);
  std::uniform_real_distribution<double> pose(-2.0, 2.0), shape(g.alpha_e - 0.1, g.alpha_c + 0.1),
      vel(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    double x[7] = {pose(rng), pose(rng), pose(rng), shape(rng), vel(rng), vel(rng), vel(rng)};
    const double tau = 100.0 * vel(rng);
    double f[7];
    ASSERT_TRUE(model->Derivatives(x, tau, f, nullptr));
    const double h = 1e-7;
    double xp[7], xm[7];
    for (int i = 0; i < 7; ++i) xp[i] = x[i] + h * f[i], xm[i] = x[i] - h * f[i];
    const double dE = (model->Energy(xp) - model->Energy(xm)) / (2 * h);
    const models::Vec<double, 4> q(x[0], x[1], x[2], x[3]);
    const models::Vec<double, 4> q_dot(f[0], f[1], f[2], f[3]);
    const double expected =
        model->InputPower(x, tau) - 2 * KreslingSystem::Rayleigh<double>(p, q, q_dot);
    EXPECT_NEAR(dE, expected, 1e-5 * (1.0 + std::abs(expected))) << trial;
  }
}

// Without friction the only external force is the constraint force at P along Y_b (tau acts
// between the face and the plate), so lambda = m a_cm . Y_b; a_cm by a central difference of the
// centre-of-mass velocity along the vector field (h = 1e-6, error ~1e-8 relative).
TEST(Kresling, LambdaIsTheLateralForceOnTheCentreOfMass) {
  KreslingParams p;
  p.c_u = p.c_k = 0.0;
  const kresling::Geometry g = kresling::MakeGeometry(p);
  testing::ExpectLambdaIsLateralForceOnCentreOfMass<KreslingSystem>(p, g.alpha_e, g.alpha_c, 100.0,
                                                                    816);
}

// Where l^2 <= 0 the segment does not exist: Derivatives reports a non-finite derivative
// (no throw, no abort) and the integrator turns it into a fault with a reason.
TEST(Kresling, LeavingThePatternsRangeIsANonFiniteDerivative) {
  const KreslingParams p = Pattern(7.0, 0.5);  // a low H: l^2 < 0 just past alpha_c
  const auto model = models::MakeModel("kresling", KreslingSystem::Table().ToMap(p));
  const kresling::Geometry g = kresling::MakeGeometry(p);
  const double bad_alpha = 2.3;
  ASSERT_LT(kresling::LengthSquared(p, g, bad_alpha), 0.0);
  const double x[7] = {0.0, 0.0, 0.0, bad_alpha, 0.1, 0.0, 0.0};
  double xdot[7], lambda = 0.0;
  EXPECT_FALSE(model->Derivatives(x, 0.0, xdot, &lambda));
  const double good[7] = {0.0, 0.0, 0.0, g.alpha_c, 0.1, 0.0, 0.0};
  EXPECT_TRUE(model->Derivatives(good, 0.0, xdot, &lambda));
  sim::Integrator integrator(*model);
  integrator.Reset(0.0, x);
  const auto r = integrator.AdvanceTo(1.0, [](double, const double*) { return 0.0; });
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.reason.empty());
  EXPECT_EQ(integrator.state()[3], bad_alpha);  // left at the last good point
}

TEST(Kresling, ShapeWellsReportAlphaEBelowAlphaC) {
  const auto model = models::MakeModel("kresling");
  const auto wells = models::ShapeWells(*model);
  ASSERT_TRUE(wells.has_value());
  EXPECT_EQ(wells->shape_index, model->IndexOf("alpha"));
  EXPECT_EQ(wells->rate_index, model->IndexOf("omega2"));
  EXPECT_EQ(wells->shape_index, 3);
  EXPECT_EQ(wells->rate_index, 6);
  const kresling::Geometry g = kresling::MakeGeometry(KreslingParams{});
  EXPECT_EQ(wells->lower, g.alpha_e);
  EXPECT_EQ(wells->upper, g.alpha_c);
  EXPECT_EQ(model->DefaultInitialState()[3], g.alpha_c);
  // The runtime parameters are used: mu_i moves both wells.
  const auto other = models::ShapeWells(*models::MakeModel("kresling", {{"mu_i", 0.7}}));
  ASSERT_TRUE(other.has_value());
  EXPECT_NEAR(other->lower, 2 * 0.3 * (kPi / 2 - kPi / 8), 1e-15);
  EXPECT_NEAR(other->upper, 2 * 0.7 * (kPi / 2 - kPi / 8), 1e-15);
}

TEST(Kresling, RejectsBadParametersByName) {
  auto rejected = [](const models::ParamMap& params) -> std::string {
    try {
      models::MakeModel("kresling", params);
    } catch (const models::ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(e.name()), std::string::npos);
      return e.name();
    }
    return "";
  };
  EXPECT_EQ(rejected({{"n", 7.5}}), "n");
  EXPECT_EQ(rejected({{"n", 2.0}}), "n");
  EXPECT_EQ(rejected({{"p", 0.0}}), "p");
  EXPECT_EQ(rejected({{"mu_i", 1.0}}), "mu_i");
  EXPECT_EQ(rejected({{"mu_i", 0.0}}), "mu_i");
  EXPECT_EQ(rejected({{"mu_i", 0.5}}), "mu_i");  // the wells merge
  EXPECT_EQ(rejected({{"mu_i", 0.3}}), "mu_i");  // alpha_e would lie above alpha_c
  EXPECT_EQ(rejected({{"H", 0.0}}), "H");        // flat-foldable: l(alpha_c) = 0
  EXPECT_EQ(rejected({{"H", -1.0}}), "H");
  EXPECT_EQ(rejected({{"K", 0.0}}), "K");
  EXPECT_EQ(rejected({{"m_c", 0.0}}), "m_c");
  EXPECT_EQ(rejected({{"m_k", -0.5}}), "m_k");
  EXPECT_EQ(rejected({{"I2", -0.01}}), "I2");
  EXPECT_EQ(rejected({{"a", -10.0}}), "a");
  EXPECT_EQ(rejected({{"c_u", NAN}}), "c_u");
  EXPECT_EQ(rejected({{"c_k", INFINITY}}), "c_k");
  EXPECT_EQ(rejected({{"n", 12.0}, {"mu_i", 0.6}, {"a", 0.0}}), "");
}

// Fig. 8.11: tau = A sin(Omega t), A = 100, Omega = 1 (the text does not say sin or cos; the
// limit cycles below are the same for cos, only the transient differs), at rest from alpha_e and
// from alpha_c. The text reports, on the limit cycle,
//   alpha_e: u_bar = 1.75e-2, omega1_bar = 1.47e-2;
//   alpha_c: u_bar = 4.15e-3, omega1_bar = 7.94e-3.
// Our model gives 1.982e-2, 1.549e-2 (+13 %, +5 %) and 6.008e-3, 9.030e-3 (+45 %, +14 %) and
// a much slower transient (from alpha_c u_bar < 0 for ~900 s; the text's Fig. 8.13 has settled
// by 300 s). Not tuned: the discrepancy is recorded in kresling.h. This test holds the text's
// qualitative claims and our own converged numbers (regression at 1 %; see the run below).
class KreslingFig811 : public ::testing::Test {
 protected:
  static constexpr double kPeriod = 2 * kPi;
  // 8 samples per period: the period means of the limit cycle's low harmonics are exact and the
  // aliasing of the 8th and higher moves them by 3e-4 relative (measured against 32 samples).
  static constexpr int kPerPeriod = 8;
  struct Mean {
    double u, omega1, omega2, alpha_min, alpha_max;
  };
  struct Run {
    Mean early;   // periods 1..20: the transient
    Mean before;  // 100 periods before the end
    Mean last;    // the last period
  };
  static Run Simulate(double alpha0, int periods) {
    const auto model = models::MakeModel("kresling");
    auto x0 = model->DefaultInitialState();
    x0[3] = alpha0;
    // rtol 1e-7 moves the means by < 1e-5 relative against rtol 1e-10 and keeps the two runs
    // (~1e4 s of simulated time, ~4e5 steps) near a second.
    sim::IntegratorOptions options;
    options.rtol = 1e-7;
    options.atol = 1e-9;
    const auto traj = testing::Simulate(
        *model, x0, periods * kPeriod, kPeriod / kPerPeriod,
        [](double t, const double*) { return 100.0 * std::sin(t); }, options);
    EXPECT_EQ(traj.size(), static_cast<size_t>(periods) * kPerPeriod + 1);
    auto mean = [&](int first_period, int count) {
      Mean m{0, 0, 0, INFINITY, -INFINITY};
      const int n = count * kPerPeriod;
      for (int j = 0; j < n; ++j) {
        const auto& x = traj[static_cast<size_t>(first_period) * kPerPeriod + j].x;
        m.u += x[4] / n;
        m.omega1 += x[5] / n;
        m.alpha_min = std::min(m.alpha_min, x[3]);
        m.alpha_max = std::max(m.alpha_max, x[3]);
      }
      // omega2_bar exactly: the change of alpha over the window divided by its length.
      const size_t a = static_cast<size_t>(first_period) * kPerPeriod;
      m.omega2 = (traj[a + n].x[3] - traj[a].x[3]) / (count * kPeriod);
      return m;
    };
    return {mean(0, 20), mean(periods - 101, 1), mean(periods - 1, 1)};
  }
};

TEST_F(KreslingFig811, LimitCyclesCircleFasterInTheExtendedWell) {
  const kresling::Geometry g = kresling::MakeGeometry(KreslingParams{});
  // The means settle within ~3500 s from alpha_e and ~6000 s from alpha_c: the yaw relaxes
  // slowly, the arm a = 10 making the inertia about P ~ m a^2 = 100.
  const Run e = Simulate(g.alpha_e, 600), c = Simulate(g.alpha_c, 960);
  for (const Run* r : {&e, &c}) {
    // The transient first runs backwards (Fig. 8.13, "travels backward briefly").
    EXPECT_LT(r->early.u, 0.0);
    // Converged: 100 periods earlier the means agree to 2e-3.
    EXPECT_NEAR(r->last.u, r->before.u, 2e-3 * std::abs(r->last.u));
    EXPECT_NEAR(r->last.omega1, r->before.omega1, 2e-3 * std::abs(r->last.omega1));
    // u_bar > 0 and omega1_bar > 0: a circle on average; omega2_bar = 0 (alpha is periodic).
    EXPECT_GT(r->last.u, 0.0);
    EXPECT_GT(r->last.omega1, 0.0);
    EXPECT_NEAR(r->last.omega2, 0.0, 1e-7);  // alpha repeats to the integration error
  }
  // Intrawell oscillations: each stays on its side of the barrier at gamma (midway).
  EXPECT_LT(e.last.alpha_max, g.gamma);
  EXPECT_GT(c.last.alpha_min, g.gamma);
  // Faster and turning faster in the extended well, but on a larger circle (Sec. 8.2.4).
  EXPECT_GT(e.last.u, 2 * c.last.u);
  EXPECT_GT(e.last.omega1, c.last.omega1);
  EXPECT_GT(e.last.u / e.last.omega1, c.last.u / c.last.omega1);
  // Our converged values (regression; the text's are listed above).
  EXPECT_NEAR(e.last.u, 1.982e-2, 0.01 * 1.982e-2);
  EXPECT_NEAR(e.last.omega1, 1.549e-2, 0.01 * 1.549e-2);
  EXPECT_NEAR(c.last.u, 6.008e-3, 0.01 * 6.008e-3);
  EXPECT_NEAR(c.last.omega1, 9.030e-3, 0.01 * 9.030e-3);
  std::printf("Fig. 8.11: alpha_e u_bar %.4g omega1_bar %.4g; alpha_c u_bar %.4g omega1_bar %.4g\n",
              e.last.u, e.last.omega1, c.last.u, c.last.omega1);
}

}  // namespace
}  // namespace sleigh
