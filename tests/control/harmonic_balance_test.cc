// Harmonic balance against the dissertation's numbers and against simulation.
#include <gtest/gtest.h>

#include <cmath>

#include "../models/simulation.h"
#include "sleigh/control/harmonic_balance.h"
#include "sleigh/control/period_meter.h"

namespace sleigh {
namespace {

constexpr double kPi = 3.14159265358979323846;
using control::SinCycle;

// Fig. 3.1's parameters (recovered from the printed solution, see viscous.h).
const models::ViscousParams kFig31{};

TEST(HarmonicBalance, ReproducesTheCoefficientsPrintedForFig31) {
  const auto sol = control::SolveForward(kFig31, 2.0, 1.0);
  ASSERT_TRUE(sol.report.converged) << sol.report.message;
  // The text prints 4 decimals: agreement to half a unit in the last digit.
  EXPECT_NEAR(sol.cycle.u_c, 0.6341, 5e-5);
  EXPECT_NEAR(sol.cycle.A_u, 0.1103, 5e-5);
  EXPECT_NEAR(sol.cycle.B_u, 0.1071, 5e-5);
  EXPECT_NEAR(sol.cycle.A_w, 0.2069, 5e-5);
  EXPECT_NEAR(sol.cycle.B_w, -0.7689, 5e-5);
  EXPECT_LE(sol.report.iterations, 6);  // the text: "after just 4 iterations"
  EXPECT_LT(sol.report.residual, 1e-10);
  for (double r : control::ForwardResiduals(kFig31, 2.0, 1.0, sol.cycle))
    EXPECT_LT(std::abs(r), 1e-10);
}

// Steady-state harmonics of a simulation under tau = A sin(Omega t): mean of u, and the
// amplitudes of u and omega on the limit cycle as (max - min)/2 — the measure that reproduces
// the text's e = 8.6e-3 for Fig. 3.1 (the first-harmonic Fourier amplitude gives 3.1e-3 there).
struct Measured {
  double u_c, C_u, C_w;
};
Measured SimulateLimitCycle(const models::Model& model, double A, double Omega, double settle) {
  const double T = 2.0 * kPi / Omega;
  const int periods = static_cast<int>(std::ceil(settle / T));
  sim::Integrator integrator(model, testing::Tight());
  integrator.Reset(0.0, model.DefaultInitialState());
  auto tau = [A, Omega](double t, const double*) { return A * std::sin(Omega * t); };
  EXPECT_TRUE(integrator.AdvanceTo(periods * T, tau).ok());
  double sum = 0.0, u_lo = 1e9, u_hi = -1e9, w_lo = 1e9, w_hi = -1e9;
  const int n = 1024;
  for (int j = 1; j <= n; ++j) {
    EXPECT_TRUE(integrator.AdvanceTo(periods * T + j * T / n, tau).ok());
    const double u = integrator.state()[3], w = integrator.state()[4];
    sum += u;
    u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
    w_lo = std::min(w_lo, w), w_hi = std::max(w_hi, w);
  }
  return {sum / n, 0.5 * (u_hi - u_lo), 0.5 * (w_hi - w_lo)};
}

double ErrorE(const SinCycle& hb, const Measured& sim) {  // (3.7)
  return std::sqrt(std::pow(hb.u_c - sim.u_c, 2) + std::pow(hb.C_u() - sim.C_u, 2) +
                   std::pow(hb.C_w() - sim.C_w, 2));
}

TEST(HarmonicBalance, ErrorAgainstSimulationMatchesTheTextForFig31) {
  const auto model = models::MakeModel("viscous");
  const auto hb = control::SolveForward(kFig31, 2.0, 1.0);
  const double e = ErrorE(hb.cycle, SimulateLimitCycle(*model, 2.0, 1.0, 400.0));
  // Text: e = 8.6e-3. We get 8.70e-3; the text rounds to two digits and its simulation
  // tolerances are unknown, so 0.5e-3 either side.
  EXPECT_NEAR(e, 8.6e-3, 0.5e-3);
}

// A grid in the efficient range where the ansatz holds: the ansatz drops harmonics above 2 Omega
// whose size grows with the heading swing beta = C_w / Omega; on points with beta <= 0.85
// (swing up to ~50 degrees) e stays below 1e-2. Beyond it e grows (A = 3, Omega = 1,
// beta = 1.12: e = 2.5e-2), which is the approximation, not the solver. Speeds >= 0.08 keep the
// slow heading transient (rate m b u_c / alpha) short enough to settle in the simulated time.
TEST(HarmonicBalance, LimitCycleErrorBelowOnePercentOnAGrid) {
  const auto model = models::MakeModel("viscous");
  const std::vector<std::pair<double, double>> grid{{0.5, 0.5}, {1.0, 1.0}, {2.0, 1.0},
                                                    {2.0, 2.0}, {3.0, 2.0}, {5.0, 2.0},
                                                    {3.0, 4.0}, {5.0, 4.0}, {8.0, 4.0}};
  const double alpha = kFig31.I + kFig31.m * kFig31.b * kFig31.b;
  for (const auto& [A, Omega] : grid) {
    const auto hb = control::SolveForward(kFig31, A, Omega);
    ASSERT_TRUE(hb.report.converged) << A << " " << Omega;
    ASSERT_LE(hb.cycle.C_w() / Omega, 0.85) << "grid point outside the stated range";
    const double v = control::AverageSpeed(hb.cycle, Omega);
    ASSERT_GE(v, 0.08);
    const double settle = std::max(200.0, 25.0 * alpha / (kFig31.m * kFig31.b * hb.cycle.u_c));
    const double e = ErrorE(hb.cycle, SimulateLimitCycle(*model, A, Omega, settle));
    EXPECT_LT(e, 1e-2) << "A = " << A << ", Omega = " << Omega;
  }
}

// Section 3.3: A for a target speed; the simulated phase-independent speed is within 2 %.
TEST(HarmonicBalance, SpeedInverseReachesTheTargetInSimulation) {
  const auto model = models::MakeModel("viscous");  // Fig. 3.1 parameters, Omega = 1
  for (double target : {0.1, 0.2, 0.5}) {
    const auto plan = control::SolveSpeed(kFig31, target, 1.0);
    ASSERT_TRUE(plan.report.converged) << plan.report.message;
    EXPECT_NEAR(control::AverageSpeed(plan.cycle, 1.0), target, 1e-9);
    const double T = 2.0 * kPi;
    control::PeriodMeter meter(0.0, T);
    const auto traj =
        testing::Simulate(*model, model->DefaultInitialState(), 80 * T, T / 200,
                          [&](double t, const double*) { return plan.A * std::sin(t); });
    for (const auto& s : traj) meter.Add(s.t, s.x[0], s.x[1], s.x[2]);
    EXPECT_NEAR(meter.Speed() / target, 1.0, 0.02) << "target " << target << " A " << plan.A;
  }
}

TEST(HarmonicBalance, SpeedInverseRefusesSpeedsBeyondTheEfficientBranch) {
  // At Omega = 1 the branch peaks near 1.2 m/s (A ~ 5.7), cf. Fig. 3.4.
  const auto plan = control::SolveSpeed(kFig31, 2.0, 1.0);
  EXPECT_FALSE(plan.report.converged);
  EXPECT_NE(plan.report.message.find("efficient range"), std::string::npos) << plan.report.message;
  EXPECT_THROW(control::SolveSpeed(kFig31, -0.1, 1.0), models::ParameterError);
  EXPECT_THROW(control::SolveSpeed(kFig31, 0.2, 0.0), models::ParameterError);
  EXPECT_THROW(control::SolveForward(kFig31, NAN, 1.0), models::ParameterError);
}

// Chapter 4 with K = 0 and omega0 = 0 is Chapter 3's speed inverse, a quarter period later:
// two different formulations (explicit (3.6) + Bessel speed vs projection + Simpson chord).
TEST(HarmonicBalance, ChapterFourReducesToChapterThree) {
  const auto ch3 = control::SolveSpeed(kFig31, 0.3, 1.0);
  const auto ch4 =
      control::SolveTracking(kFig31, 0.3, 1.0, 0.0, 0.0, control::SineExpansion::kCubic,
                             control::HeadingPhase::MeanOffset(0.0));
  ASSERT_TRUE(ch3.report.converged && ch4.report.converged) << ch4.report.message;
  EXPECT_NEAR(ch4.A, ch3.A, 1e-7);
  EXPECT_NEAR(ch4.tau0, 0.0, 1e-9);
  EXPECT_NEAR(ch4.cycle.u0, ch3.cycle.u_c, 1e-7);
  EXPECT_NEAR(ch4.cycle.A_w1, -ch3.cycle.B_w, 1e-7);
  EXPECT_NEAR(ch4.cycle.B_w1, ch3.cycle.A_w, 1e-7);
  EXPECT_NEAR(ch4.cycle.A_u2, -ch3.cycle.A_u, 1e-7);
  EXPECT_NEAR(ch4.cycle.B_u2, -ch3.cycle.B_u, 1e-7);
  EXPECT_NEAR(control::ChordSpeed(kFig31, ch4.cycle, 1.0), 0.3, 1e-9);
}

TEST(HarmonicBalance, MeanAlignedLinePlanNeedsNoConstantTorque) {
  const models::ViscousParams fig42{1.0, 1.0, 1.0, 1.0};
  const auto aligned =
      control::SolveTracking(fig42, 0.2, 1.0, -1.0, 0.0, control::SineExpansion::kCubic,
                             control::HeadingPhase::MeanOffset(0.0));
  ASSERT_TRUE(aligned.report.converged);
  EXPECT_NEAR(aligned.tau0, 0.0, 1e-9);  // the symmetric cycle: <u omega> = 0, <sin e> = 0
  // The text's (4.7) convention pins theta(0) = theta_r(0) and needs a large tau0 on a line.
  const auto text = control::SolveTracking(fig42, 0.2, 1.0, -1.0, 0.0);
  ASSERT_TRUE(text.report.converged);
  EXPECT_GT(std::abs(text.tau0), 0.3);
  EXPECT_LE(text.report.iterations, 60);
}

}  // namespace
}  // namespace sleigh
