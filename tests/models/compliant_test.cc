// Compliant bistable sleigh, Ch. 8.1: the potential's wells, the centre of mass (8.9) read back
// from the mass matrix, conservation, the rigid-sleigh embedding, and the limit cycles of Fig. 8.4.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "numerics.h"
#include "simulation.h"
#include "sleigh/models/compliant.h"

namespace sleigh {
namespace {

using models::CompliantParams;
using models::CompliantSystem;
namespace compliant = models::compliant;

constexpr double kPi = 3.14159265358979323846;

// Central second difference of V, (8.2) as printed: independent of the closed-form (8.3).
// With h = 1e-4 the truncation error is ~h^2 V''''/12 < 1e-8 and round-off ~eps V / h^2 ~ 3e-8.
double Curvature(const CompliantParams& p, double phi) {
  const double h = 1e-4;
  return (compliant::Potential(p, phi + h) - 2.0 * compliant::Potential(p, phi) +
          compliant::Potential(p, phi - h)) /
         (h * h);
}

TEST(Compliant, PotentialIsBistableWithMinimaEitherSideOfPiOverTwo) {
  const CompliantParams p;  // l1 = 1, l2 = 2, k1 = 0.578, k2 = 2.289 (Fig. 8.2)
  ASSERT_TRUE(compliant::Bistable(p));
  EXPECT_NEAR(compliant::CriticalRatio(p), (kPi / 6.0) / std::sqrt(3.0), 1e-15);
  const auto wells = compliant::Wells(p);
  ASSERT_TRUE(wells.has_value());
  EXPECT_GT(wells->phi1, 0.0);
  EXPECT_LT(wells->phi1, kPi / 2);
  EXPECT_GT(wells->phi2, kPi / 2);
  EXPECT_LT(wells->phi2, kPi);
  // V is even about pi/2; bisection to round-off leaves ~1e-15.
  EXPECT_NEAR(wells->phi1 + wells->phi2, kPi, 1e-12);
  for (double phi : {wells->phi1, wells->phi2}) {
    EXPECT_NEAR(compliant::PotentialSlope(p, phi), 0.0, 1e-12);
    EXPECT_GT(Curvature(p, phi), 0.1);  // a genuine minimum, not an inflection
  }
  EXPECT_LT(Curvature(p, kPi / 2), -0.1);  // the maximum between them (corrected (8.3))
  EXPECT_GT(compliant::Potential(p, kPi / 2), compliant::Potential(p, wells->phi1) + 0.02);
  // The slope formula agrees with a central difference of (8.2) (error ~h^2 = 1e-8).
  for (double phi = 0.2; phi < 3.0; phi += 0.3) {
    const double h = 1e-4;
    const double fd =
        (compliant::Potential(p, phi + h) - compliant::Potential(p, phi - h)) / (2 * h);
    EXPECT_NEAR(compliant::PotentialSlope(p, phi), fd, 1e-7) << phi;
  }
  // The defaults put the centre of mass just behind P in the closed well (Sec. 8.1.4,
  // l_c(phi1) = -epsilon) and well ahead of it in the open well.
  EXPECT_LT(compliant::CentreOfMass(p, wells->phi1), 0.0);
  EXPECT_GT(compliant::CentreOfMass(p, wells->phi1), -0.1);
  EXPECT_GT(compliant::CentreOfMass(p, wells->phi2), 0.5);
}

TEST(Compliant, CriticalRatioIsWhereTheCurvatureAtPiOverTwoChangesSign) {
  CompliantParams p;
  for (double l2 : {1.2, 2.0, 5.0}) {
    p.l2 = l2;
    const double critical = compliant::CriticalRatio(p);
    // 1 % either side: V''(pi/2) = 4 k1 - 4 k2 * critical, i.e. +-0.04 k1, far above the
    // difference-quotient error (< 1e-7).
    p.k1 = 0.99 * critical * p.k2;
    EXPECT_LT(Curvature(p, kPi / 2), 0.0) << l2;
    EXPECT_TRUE(compliant::Bistable(p));
    EXPECT_TRUE(compliant::Wells(p).has_value());
    p.k1 = 1.01 * critical * p.k2;
    EXPECT_GT(Curvature(p, kPi / 2), 0.0) << l2;
    EXPECT_FALSE(compliant::Bistable(p));
    EXPECT_FALSE(compliant::Wells(p).has_value());
    // A single well: V decreases up to pi/2 and increases after it.
    for (double phi = 0.05; phi < kPi - 0.05; phi += 0.05) {
      if (std::abs(phi - kPi / 2) < 1e-3) continue;
      EXPECT_EQ(compliant::PotentialSlope(p, phi) > 0.0, phi > kPi / 2) << l2 << " " << phi;
    }
  }
}

// M(q) = sum m_i J_i^T J_i: its theta column holds the first moment of mass, so the centre of
// mass in the body frame is X = (cos th M_12 - sin th M_02) / m, Y = -(sin th M_12 + cos th M_02)
// / m, m = M_00. X must be (8.9) and Y = 0 (symmetric about X_b).
TEST(Compliant, CentreOfMassFromTheMassMatrixIsEquation89) {
  CompliantParams p;
  p.m1 = 0.3;  // unequal masses, so every term of (8.9) is weighed
  p.m2 = 0.7;
  p.m3 = 1.1;
  std::mt19937 rng(89);
  std::uniform_real_distribution<double> heading(-3.0, 3.0), shape(0.05, kPi - 0.05);
  for (int trial = 0; trial < 50; ++trial) {
    const double th = heading(rng), phi = shape(rng);
    const models::Vec<double, 4> q(0.4, -1.2, th, phi);
    const auto M = CompliantSystem::MassMatrix<double>(p, q);
    const double m = M(0, 0);
    EXPECT_NEAR(m, p.m1 + p.m2 + 2 * p.m3, 1e-14);
    const double X = (std::cos(th) * M(1, 2) - std::sin(th) * M(0, 2)) / m;
    const double Y = -(std::sin(th) * M(1, 2) + std::cos(th) * M(0, 2)) / m;
    const double B0 = std::sqrt(p.l2 * p.l2 - p.l1 * p.l1 * std::sin(phi) * std::sin(phi));
    const double lc_89 = ((B0 - p.l1 * std::cos(phi)) * p.m2 - 2 * p.l1 * std::cos(phi) * p.m3) /
                         (p.m1 + p.m2 + 2 * p.m3);
    // A handful of flops on O(1) numbers: agreement to a few ulps.
    EXPECT_NEAR(X, lc_89, 1e-14) << phi;
    EXPECT_NEAR(compliant::CentreOfMass(p, phi), lc_89, 1e-14) << phi;
    EXPECT_NEAR(Y, 0.0, 1e-14) << phi;
  }
}

// With c = 0 and tau = 0 the energy is conserved. Fig. 8.3's initial condition (1, 0.1, 0, phi1)
// leaves the closed well and oscillates between the wells, so the test crosses the barrier.
TEST(Compliant, UndampedUnforcedEnergyIsConserved) {
  const auto model = models::MakeModel(
      "compliant", {{"c1", 0.0}, {"c2", 0.0}, {"c3", 0.0}, {"c4", 0.0}, {"c_m", 0.0}});
  auto x0 = model->DefaultInitialState();
  x0[4] = 1.0;
  x0[5] = 0.1;
  const auto traj = testing::Simulate(*model, x0, 100.0, 0.5, testing::NoTorque, testing::Tight());
  ASSERT_EQ(traj.size(), 201u);
  const double e0 = model->Energy(x0.data());
  const auto wells = models::ShapeWells(*model);
  ASSERT_TRUE(wells.has_value());
  double worst = 0.0, phi_max = 0.0;
  for (const auto& s : traj) {
    worst = std::max(worst, std::abs(model->Energy(s.x.data()) - e0) / e0);
    phi_max = std::max(phi_max, s.x[3]);
  }
  // CVODE at rtol 1e-12 over ~3.6e3 steps: the local errors add up (measured 8e-12);
  // 1e-9 leaves room for other compilers and still catches a wrong sign anywhere in the engine.
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(phi_max, kPi / 2);  // the trajectory did cross to the open side (Fig. 8.3 (d))
  // Fig. 8.3 (b): with l_c(phi1) < 0 and u > 0 the perturbation omega1(0) = 0.1 first grows
  // (measured max 0.337 at t = 51), then decays once the interwell oscillations make l_c > 0 on
  // average (measured 2.4e-4 at t = 100).
  double w_max = 0.0;
  for (const auto& s : traj) w_max = std::max(w_max, std::abs(s.x[5]));
  EXPECT_GT(w_max, 0.3);
  EXPECT_LT(std::abs(traj.back().x[5]), 1e-3);
}

// Sec. 8.1.3: unforced and undamped, omega1 = 0 is invariant: the sleigh runs on a straight line
// while the shape oscillates.
TEST(Compliant, StraightLineIsInvariantWithoutForcing) {
  const auto model = models::MakeModel(
      "compliant", {{"c1", 0.0}, {"c2", 0.0}, {"c3", 0.0}, {"c4", 0.0}, {"c_m", 0.0}});
  auto x0 = model->DefaultInitialState();
  x0[2] = 0.3;  // theta
  x0[4] = 1.0;  // u
  x0[6] = 0.4;  // omega2: the shape oscillates
  const auto traj = testing::Simulate(*model, x0, 50.0, 0.5, testing::NoTorque, testing::Tight());
  double phi_min = 10.0, phi_max = -10.0;
  for (const auto& s : traj) {
    // omega1_dot is proportional to omega1 (the mass distribution is symmetric about X_b), so
    // it stays 0 up to the round-off of the mass matrix's cancelling m3/m4 terms (~1e-17),
    // which the unstable direction (l_c u < 0 at phi1) amplifies by at most e^(0.1 t) here.
    EXPECT_LT(std::abs(s.x[5]), 1e-12) << s.t;
    EXPECT_NEAR(s.x[2], 0.3, 1e-12) << s.t;
    phi_min = std::min(phi_min, s.x[3]);
    phi_max = std::max(phi_max, s.x[3]);
  }
  EXPECT_GT(phi_max - phi_min, 0.1);
  // The path is the straight line through the origin at heading 0.3.
  const auto& end = traj.back().x;
  EXPECT_NEAR(end[1], std::tan(0.3) * end[0], 1e-9 * std::abs(end[0]));
  EXPECT_GT(end[0], 10.0);
}

// Near a fixed point (u0, 0, 0, phi_e) the rigid-sleigh dynamics (8.10) are embedded:
// omega1_dot = -m l_c u0 omega1 / (I + m l_c^2) with I + m l_c^2 the inertia about P.
// The eigenvalue is negative iff sign(u0) = sign(l_c) (Table 8.1).
TEST(Compliant, RigidSleighEigenvalueAtTheWellsIsEquation810) {
  const CompliantParams p;
  const auto model = models::MakeModel(
      "compliant", {{"c1", 0.0}, {"c2", 0.0}, {"c3", 0.0}, {"c4", 0.0}, {"c_m", 0.0}},
      models::EvalPath::kEngine);
  const auto wells = compliant::Wells(p);
  ASSERT_TRUE(wells.has_value());
  const double m = p.m1 + p.m2 + 2 * p.m3;
  for (double phi : {wells->phi1, kPi / 2, wells->phi2}) {
    const double lc = compliant::CentreOfMass(p, phi);
    const double b2 = compliant::B0(p, phi) - p.l1 * std::cos(phi);
    const double I_P = p.m2 * b2 * b2 + 2 * p.m3 * p.l1 * p.l1;
    for (double u0 : {-2.0, 1.0}) {
      // omega1_dot is odd in omega1, so omega1_dot / omega1 = rate + O(omega1^2) = 1e-16.
      const double w = 1e-8;
      const double x[7] = {0.0, 0.0, 0.0, phi, u0, w, 0.0};
      double xdot[7];
      ASSERT_TRUE(model->Derivatives(x, 0.0, xdot, nullptr));
      const double rate = -m * lc * u0 / I_P;
      EXPECT_NEAR(xdot[5] / w, rate, 1e-9 * (1.0 + std::abs(rate))) << phi << " " << u0;
    }
  }
  // At the closed well l_c < 0: forward motion (u0 > 0) is unstable, as in Fig. 8.3.
  EXPECT_LT(compliant::CentreOfMass(p, wells->phi1), 0.0);
}

// Energy balance dE/dt = tau B^T q_dot - 2 R (R is quadratic in q_dot), checked on random states
// with the default damping: E along the vector field by a central difference of step h = 1e-6
// (error ~h^2 |E'''| + eps |E| / h ~ 1e-9).
TEST(Compliant, EnergyRateIsInputPowerMinusTwiceRayleigh) {
  const CompliantParams p;
  const auto model = models::MakeModel("compliant", {{"c_m", 0.02}});
  std::mt19937 rng(813);
  std::uniform_real_distribution<double> pose(-2.0, 2.0), shape(0.4, kPi - 0.4), vel(-1.0, 1.0);
  CompliantParams pd = p;
  pd.c_m = 0.02;
  for (int trial = 0; trial < 40; ++trial) {
    double x[7] = {pose(rng), pose(rng), pose(rng), shape(rng), vel(rng), vel(rng), vel(rng)};
    const double tau = 2.0 * vel(rng);
    double f[7];
    ASSERT_TRUE(model->Derivatives(x, tau, f, nullptr));
    const double h = 1e-6;
    double xp[7], xm[7];
    for (int i = 0; i < 7; ++i) xp[i] = x[i] + h * f[i], xm[i] = x[i] - h * f[i];
    const double dE = (model->Energy(xp) - model->Energy(xm)) / (2 * h);
    const models::Vec<double, 4> q(x[0], x[1], x[2], x[3]);
    const models::Vec<double, 4> q_dot(f[0], f[1], f[2], f[3]);
    const double R = CompliantSystem::Rayleigh<double>(pd, q, q_dot);
    EXPECT_NEAR(dE, model->InputPower(x, tau) - 2 * R, 1e-7) << trial;
  }
}

// The constraint force is the only external force (c = 0; tau is internal), applied at P along
// Y_b: lambda = m a_cm . Y_b, with the centre of mass acceleration from a central difference of
// its velocity along the vector field (h = 1e-6: error ~1e-9).
TEST(Compliant, LambdaIsTheLateralForceOnTheCentreOfMass) {
  CompliantParams p;
  p.c1 = p.c2 = p.c3 = p.c4 = 0.0;
  testing::ExpectLambdaIsLateralForceOnCentreOfMass<CompliantSystem>(p, 0.4, kPi - 0.4, 2.0, 95);
}

// Fig. 8.4/8.5 (tau = A cos(1.5 t), c1..c4 = 0.05): from the closed well A = 1.5 drives the sleigh
// backwards and A = 2.2 forwards (phi then oscillates about a larger mean with l_c(phi_bar) > 0);
// from the open well A = 1.5 drives it forwards much faster. The text gives no numbers; we check
// the signs and the order, and the explanation the text gives (sign of l_c at the mean shape).
TEST(Compliant, Fig84LimitCyclesReverseDirectionWithAmplitude) {
  const auto model = models::MakeModel("compliant");
  const auto wells = models::ShapeWells(*model);
  ASSERT_TRUE(wells.has_value());
  const CompliantParams p;
  constexpr double kOmega = 1.5, kPeriod = 2 * kPi / kOmega;
  // 100 periods = 419 s: the translational transient decays like exp(-t sum(c) / m) = exp(-t / 15)
  // and the means of the last period then agree with those after 300 periods to 1e-9.
  constexpr int kPerPeriod = 64, kPeriods = 100;
  struct Mean {
    double u, omega1, phi;
  };
  auto run = [&](double phi0, double A) {
    auto x0 = model->DefaultInitialState();
    x0[3] = phi0;
    auto o = testing::Tight();
    o.rtol = 1e-10;
    o.atol = 1e-12;
    const auto traj = testing::Simulate(
        *model, x0, kPeriods * kPeriod, kPeriod / kPerPeriod,
        [A](double t, const double*) { return A * std::cos(kOmega * t); }, o);
    Mean mean{0, 0, 0};
    for (int j = 0; j < kPerPeriod; ++j) {
      const auto& x = traj[traj.size() - 1 - kPerPeriod + j].x;
      mean.u += x[4] / kPerPeriod;
      mean.omega1 += x[5] / kPerPeriod;
      mean.phi += x[3] / kPerPeriod;
    }
    return mean;
  };
  const Mean back = run(wells->lower, 1.5), fwd = run(wells->lower, 2.2),
             open = run(wells->upper, 1.5);
  // Measured: u_bar = -0.0312, +0.0124, +0.245; every omega1_bar < 1e-9 (straight on average).
  EXPECT_LT(back.u, -0.01);
  EXPECT_GT(fwd.u, 0.005);
  EXPECT_GT(open.u, 5 * fwd.u);
  for (const Mean& m : {back, fwd, open}) EXPECT_LT(std::abs(m.omega1), 1e-6);
  // Intrawell: each stays on its side of pi/2, and the sign of l_c at the mean shape is the
  // sign of the motion.
  EXPECT_LT(back.phi, kPi / 2);
  EXPECT_LT(fwd.phi, kPi / 2);
  EXPECT_GT(open.phi, kPi / 2);
  EXPECT_GT(fwd.phi, back.phi);
  EXPECT_LT(compliant::CentreOfMass(p, back.phi), 0.0);
  EXPECT_GT(compliant::CentreOfMass(p, fwd.phi), 0.0);
}

TEST(Compliant, ShapeWellsReportPhiAndItsRate) {
  const auto model = models::MakeModel("compliant");
  const auto wells = models::ShapeWells(*model);
  ASSERT_TRUE(wells.has_value());
  EXPECT_EQ(wells->shape_index, model->IndexOf("phi"));
  EXPECT_EQ(wells->rate_index, model->IndexOf("omega2"));
  EXPECT_EQ(wells->shape_index, 3);
  EXPECT_EQ(wells->rate_index, 6);
  const auto minima = compliant::Wells(CompliantParams{});
  EXPECT_EQ(wells->lower, minima->phi1);
  EXPECT_EQ(wells->upper, minima->phi2);
  EXPECT_EQ(model->DefaultInitialState()[3], minima->phi1);
  // The runtime parameters are used: a stiffer k1 moves the wells towards pi/2 ...
  const auto stiffer = models::MakeModel("compliant", {{"k1", 0.65}});
  const auto w2 = models::ShapeWells(*stiffer);
  ASSERT_TRUE(w2.has_value());
  EXPECT_GT(w2->lower, wells->lower);
  EXPECT_LT(w2->upper, wells->upper);
  // ... and past the critical ratio (0.3023 k2 = 0.692) there is one well and no Wells.
  EXPECT_FALSE(models::ShapeWells(*models::MakeModel("compliant", {{"k1", 0.75}})).has_value());
  EXPECT_FALSE(models::ShapeWells(*models::MakeModel("viscous")).has_value());
}

TEST(Compliant, RejectsBadParametersByName) {
  auto rejected = [](const models::ParamMap& params) -> std::string {
    try {
      models::MakeModel("compliant", params);
    } catch (const models::ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(e.name()), std::string::npos);
      return e.name();
    }
    return "";
  };
  EXPECT_EQ(rejected({{"l1", 0.0}}), "l1");
  EXPECT_EQ(rejected({{"l2", 1.0}}), "l2");  // l2 = l1
  EXPECT_EQ(rejected({{"l2", 0.5}}), "l2");
  EXPECT_EQ(rejected({{"k1", -0.1}}), "k1");
  EXPECT_EQ(rejected({{"k2", NAN}}), "k2");
  EXPECT_EQ(rejected({{"m1", 0.0}}), "m1");
  EXPECT_EQ(rejected({{"m2", -1.0}}), "m2");
  EXPECT_EQ(rejected({{"m3", 0.0}}), "m3");
  EXPECT_EQ(rejected({{"c3", -0.05}}), "c3");
  EXPECT_EQ(rejected({{"c_m", INFINITY}}), "c_m");
  EXPECT_EQ(rejected({{"m4", 1.0}}), "m4");  // m4 = m3 is not a parameter
  EXPECT_EQ(rejected({{"m2", 0.0}}), "");    // m2 = 0 is allowed (Sec. 8.1.2)
}

}  // namespace
}  // namespace sleigh
