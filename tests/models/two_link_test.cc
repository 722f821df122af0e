// Two-link sleigh, Ch. 7: the hinge position (2 eps, not the printed 3 eps), the printed equations
// as the 3 eps special case, power balance, and the forced serpentine motion of Fig. 7.2a.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "numerics.h"
#include "simulation.h"
#include "sleigh/models/two_link.h"

namespace sleigh {
namespace {

using models::TwoLinkGeometry;
using models::TwoLinkParams;
using models::TwoLinkSystem;
using testing::ExpectRejected;

constexpr double kPi = 3.14159265358979323846;
constexpr int kTheta = 2, kDelta = 3, kU = 4, kW1 = 5, kW2 = 6;  // indices in x

// Locked centre of mass (distance ahead of P) and rotational inertia about P of the model's mass
// matrix at delta = 0: S^T M S is the locked inertia in (u, omega1, omega2), and its omega1
// diagonal entry is the inertia about P (P is at rest when u = 0); the centre of mass follows from
// the total momentum M(0, 1) column: x_dot-row of M times q_dot for a unit omega1 about P.
struct Locked {
  double com, inertia_about_P;
};
Locked LockedAtZero(const TwoLinkParams& p) {
  const Eigen::Vector4d q(0.0, 0.0, 0.0, 0.0);
  const auto M = TwoLinkSystem::MassMatrix<double>(p, q);
  const auto S = TwoLinkSystem::KinematicMap<double>(p, q);
  const Eigen::Matrix3d Mb = S.transpose() * M * S;
  // Rotating about P at unit rate moves the centre of mass at speed com along Y: p_y = 1 * com.
  const Eigen::Vector4d q_dot = S * Eigen::Vector3d(0.0, 1.0, 0.0);
  return {(M * q_dot)(1), Mb(1, 1)};
}

TEST(TwoLink, HingeAtTwoEpsMatchesTheOneLinkAtDeltaZero) {
  const auto one = models::MakeModel("one_link");
  for (double eps : {0.1, 0.25, 0.5, 0.8}) {
    TwoLinkParams p;
    p.eps = eps;  // gamma = 1/12: uniform plates
    const Locked locked = LockedAtZero(p);
    // One-link: centre of mass 1 ahead of P, inertia about P 5 gamma + 1 (exact up to round-off).
    EXPECT_NEAR(locked.com, 1.0, 1e-14) << "eps " << eps;
    EXPECT_NEAR(locked.inertia_about_P, 5.0 / 12.0 + 1.0, 1e-14) << "eps " << eps;
    // The one-link's own locked inertia, from its model: (u_dot, omega_dot) under a unit torque
    // from rest is (0, 1 / (5 gamma + 1)).
    const double x[5] = {0, 0, 0, 0, 0};
    double xdot[5];
    ASSERT_TRUE(one->Derivatives(x, 1.0, xdot, nullptr));
    EXPECT_NEAR(1.0 / xdot[4], locked.inertia_about_P, 1e-14);

    // The printed hinge h = 3 eps puts the centre of mass at 1 + eps - eps^2.
    const TwoLinkGeometry g3 = TwoLinkSystem::Geometry(p, 3.0 * eps);
    const double com3 = g3.m_tail * g3.r_tail + g3.m_head * (g3.hinge + g3.r_head);
    EXPECT_NEAR(com3, 1.0 + eps - eps * eps, 1e-14);
    EXPECT_GT(std::abs(com3 - 1.0), 0.05);
  }
  // The inertia matches only for uniform plates: with gamma != 1/12 the links' own inertias do
  // not add up to the whole plate's (the text's comparison assumes gamma = 1/12).
  TwoLinkParams p;
  p.gamma = 0.2;
  EXPECT_GT(std::abs(LockedAtZero(p).inertia_about_P - (5.0 * 0.2 + 1.0)), 0.01);
}

// The printed Ch. 7 matrix and right-hand side are exactly the derivation with h = 3 eps (M_23
// read with its closing parenthesis after "+ 1").
TEST(TwoLink, PrintedEquationsAreTheHingeAtThreeEps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.05, 0.95), angle(-3.0, 3.0), rate(-2.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    TwoLinkParams p;
    p.eps = unit(rng);
    p.gamma = 0.2 * unit(rng);
    p.K = 10.0 * unit(rng);
    const double e = p.eps, gm = p.gamma, d = angle(rng), s = std::sin(d), c = std::cos(d);
    const double u = rate(rng), w1 = rate(rng), w2 = rate(rng), tau = rate(rng);
    const double e1 = (e - 1.0) * (e - 1.0);
    const TwoLinkGeometry g3 = TwoLinkSystem::Geometry(p, 3.0 * e);
    const Eigen::Matrix3d M = TwoLinkSystem::LockedInertia(g3, d);
    const double M22 = 6.0 * e * e1 * c - 9.0 * e * e * e + (12.0 * gm + 12.0) * e * e +
                       (-12.0 * gm - 3.0) * e + 5.0 * gm + 1.0;
    const double M23 = -(e - 1.0) * (4.0 * e * e * gm - 3.0 * e * e * c - 8.0 * e * gm +
                                     3.0 * e * c + e * e + 5.0 * gm - 2.0 * e + 1.0);
    const double M33 =
        -(e - 1.0) * (4.0 * e * e * gm + e * e - 8.0 * e * gm - 2.0 * e + 5.0 * gm + 1.0);
    // Polynomials of degree 3 in eps on O(1) numbers: agreement to round-off.
    EXPECT_NEAR(M(0, 0), 1.0, 1e-14);
    EXPECT_NEAR(M(0, 1), -s * e1, 1e-14);
    EXPECT_NEAR(M(0, 2), -s * e1, 1e-14);
    EXPECT_NEAR(M(1, 1), M22, 1e-13);
    EXPECT_NEAR(M(1, 2), M23, 1e-13);
    EXPECT_NEAR(M(2, 2), M33, 1e-13);
    const Eigen::Vector3d g = TwoLinkSystem::Rhs(g3, p, d, Eigen::Vector3d(u, w1, w2), tau);
    EXPECT_NEAR(g(0), (w2 + w1) * (w2 + w1) * e1 * c + (-2.0 * e + 3.0) * e * w1 * w1 - p.c_u * u,
                1e-13);
    EXPECT_NEAR(g(1),
                3.0 * e * (2.0 * w1 + w2) * e1 * w2 * s - w1 * u * e1 * c +
                    (2.0 * e - 3.0) * w1 * u * e - p.c_omega * w1,
                1e-13);
    EXPECT_NEAR(g(2),
                -w1 * u * e1 * c - 3.0 * w1 * w1 * e * e1 * s - p.K * d - w2 * p.c_delta + tau,
                1e-13);
  }
}

// The printed variant is selectable: hinge = 3 makes the catalogue model (both evaluation paths)
// integrate the printed equations, LockedInertia(3 eps)^-1 Rhs(3 eps) above; the default stays 2.
TEST(TwoLink, HingeParameterSelectsThePrintedEquations) {
  std::mt19937 rng(73);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  TwoLinkParams p;
  p.hinge = 3.0;
  const TwoLinkGeometry g3 = TwoLinkSystem::Geometry(p, 3.0 * p.eps);
  for (auto path : {models::EvalPath::kClosedForm, models::EvalPath::kEngine}) {
    const auto printed = models::MakeModel("two_link", {{"hinge", 3.0}}, path);
    for (int i = 0; i < 20; ++i) {
      const std::vector<double> x{d(rng), d(rng), d(rng), d(rng), d(rng), d(rng), d(rng)};
      const double tau = d(rng);
      std::vector<double> xdot(7);
      ASSERT_TRUE(printed->Derivatives(x.data(), tau, xdot.data(), nullptr));
      const Eigen::Vector3d v(x[kU], x[kW1], x[kW2]);
      const Eigen::Vector3d expected = TwoLinkSystem::LockedInertia(g3, x[kDelta])
                                           .ldlt()
                                           .solve(TwoLinkSystem::Rhs(g3, p, x[kDelta], v, tau));
      // a 3 x 3 solve of O(1-10) numbers, the engine's via a 4 x 4 mass matrix: round-off
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(xdot[kU + k], expected(k), 1e-10) << "state " << i;
    }
  }
  EXPECT_EQ(models::MakeModel("two_link")->Params().at("hinge"), 2.0);
  ExpectRejected([] { models::MakeModel("two_link", {{"hinge", 0.0}}); }, "hinge");
}

TEST(TwoLink, EnergyBalanceWithDissipationAndTorque) {
  // dE/dt = tau omega2 - (c_u u^2 + c_omega omega1^2 + c_delta omega2^2), E = T + 1/2 K delta^2.
  const models::ParamMap params{{"eps", 0.35}, {"gamma", 0.1},    {"K", 3.0},
                                {"c_u", 0.5},  {"c_omega", 0.25}, {"c_delta", 2.0}};
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  for (auto path : {models::EvalPath::kClosedForm, models::EvalPath::kEngine}) {
    const auto model = models::MakeModel("two_link", params, path);
    for (int i = 0; i < 50; ++i) {
      const std::vector<double> x{d(rng), d(rng), d(rng), d(rng), d(rng), d(rng), d(rng)};
      const double tau = d(rng), u = x[kU], w1 = x[kW1], w2 = x[kW2];
      const double expected = tau * w2 - (0.5 * u * u + 0.25 * w1 * w1 + 2.0 * w2 * w2);
      // Central differences of E (numerics.h): ~1e-9 on these O(10) rates.
      EXPECT_NEAR(testing::NumericalEnergyRate(*model, x, tau), expected, 1e-7) << "state " << i;
    }
  }
}

// Fig. 7.2a: tau = 15 cos(20 t) from rest (Fig. 7.3's parameters) gives a limit cycle whose path
// is a straight serpentine line: omega1 has zero period mean, the heading a constant mean.
class TwoLinkForced : public ::testing::Test {
 protected:
  static constexpr double kA = 15.0, kOmega = 20.0, kPeriod = 2.0 * kPi / kOmega;
  static constexpr int kPerPeriod = 64, kPeriods = 100;  // t_end = 31.4

  static double Torque(double t, const double*) { return kA * std::cos(kOmega * t); }
  static double PeriodMean(const std::vector<testing::Sample>& s, int period, int index) {
    double sum = 0.0;
    for (int j = 0; j < kPerPeriod; ++j) sum += s[period * kPerPeriod + j].x[index];
    return sum / kPerPeriod;
  }
  // Distance travelled per period divided by the period, over the last period.
  static double NetSpeed(const std::vector<testing::Sample>& s) {
    const auto& a = s[(kPeriods - 1) * kPerPeriod].x;
    const auto& b = s[kPeriods * kPerPeriod].x;
    return std::hypot(b[0] - a[0], b[1] - a[1]) / kPeriod;
  }
  std::vector<testing::Sample> Run(const std::string& id) {
    const auto model = models::MakeModel(id);
    return testing::Simulate(*model, model->DefaultInitialState(), kPeriods * kPeriod,
                             kPeriod / kPerPeriod, Torque, testing::Tight());
  }
};

TEST_F(TwoLinkForced, SettlesToStraightSerpentineMotion) {
  const auto traj = Run("two_link");
  ASSERT_EQ(traj.size(), static_cast<size_t>(kPeriods * kPerPeriod + 1));
  // Transient: c_u = 1 damps u like exp(-t); by t = 25 (period 80) it is below 1e-10.
  const int a = kPeriods - 2, b = kPeriods - 1;
  for (int j = 0; j < kPerPeriod; ++j)
    for (int i : {kDelta, kU, kW1, kW2})
      EXPECT_NEAR(traj[a * kPerPeriod + j].x[i], traj[b * kPerPeriod + j].x[i], 1e-8) << i;
  // Trapezoid means over a period (spectrally accurate for a periodic orbit; the residual is
  // the integration error). The text: "the limit cycle is such that the integral of omega over a
  // period is 0". Measured: |mean omega1| ~ 1e-10, mean theta -3.7e-4 rad.
  EXPECT_NEAR(PeriodMean(traj, b, kW1), 0.0, 1e-8);
  EXPECT_NEAR(PeriodMean(traj, a, kTheta), PeriodMean(traj, b, kTheta), 1e-8);
  // Serpentine: the heading swings around its mean (by about +-0.35 rad); the sleigh advances.
  double th_min = 1e9, th_max = -1e9;
  const double th_mean = PeriodMean(traj, b, kTheta);
  for (int j = 0; j < kPerPeriod; ++j) {
    th_min = std::min(th_min, traj[b * kPerPeriod + j].x[kTheta] - th_mean);
    th_max = std::max(th_max, traj[b * kPerPeriod + j].x[kTheta] - th_mean);
  }
  EXPECT_LT(th_min, -0.1);
  EXPECT_GT(th_max, 0.1);
  EXPECT_GT(PeriodMean(traj, b, kU), 1.0);  // measured 1.34 L/s
}

// Ch. 7's point: for the same input the two-link sleigh is much faster than the one-link one.
TEST_F(TwoLinkForced, IsMuchFasterThanTheOneLinkSleigh) {
  const double two = NetSpeed(Run("two_link")), one = NetSpeed(Run("one_link"));
  // Measured: about 1.3 vs 0.14 L/s at A = 15, Omega = 20.
  EXPECT_GT(two, 5.0 * one);
  EXPECT_GT(one, 0.05);
}

TEST(TwoLink, RejectsBadParametersByName) {
  auto make = [](models::ParamMap p) { return [p] { models::MakeModel("two_link", p); }; };
  ExpectRejected(make({{"eps", 0.0}}), "eps");
  ExpectRejected(make({{"eps", 1.0}}), "eps");
  ExpectRejected(make({{"eps", NAN}}), "eps");
  ExpectRejected(make({{"gamma", -0.1}}), "gamma");
  ExpectRejected(make({{"K", -1.0}}), "K");
  ExpectRejected(make({{"c_u", -1.0}}), "c_u");
  ExpectRejected(make({{"c_omega", INFINITY}}), "c_omega");
  ExpectRejected(make({{"c_delta", -1.0}}), "c_delta");
  ExpectRejected(make({{"h", 0.3}}), "h");
}

}  // namespace
}  // namespace sleigh
