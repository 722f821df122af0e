// The error e of (3.7) for Fig. 3.1 (the viscous sleigh's default parameters, tau = 2 sin t):
// the text finds e = 8.6e-3 "two orders of magnitude smaller than the coefficients".
#include <gtest/gtest.h>

#include <cmath>

#include "sleigh/analysis/limit_cycle_error.h"
#include "sleigh/control/harmonic_balance.h"
#include "sleigh/models/viscous.h"

namespace sleigh::analysis {
namespace {

struct Fig31 {
  std::unique_ptr<models::Model> model = models::MakeModel("viscous", {});
  control::PeriodicTorque torque{2.0, 1.0};
  control::SinCycle cycle;
  Fig31() {
    const auto p = models::ViscousSystem::Table().Apply(model->Params());
    const auto sol = control::SolveForward(p, torque.A, torque.Omega);
    EXPECT_TRUE(sol.report.converged);
    cycle = sol.cycle;
  }
};

// With C_u*, C_w* read as half the peak-to-peak range of the simulated cycle, ours is 8.70e-3.
// Tolerance 0.15e-3: the text prints two digits (+-0.05e-3) and says nothing of its integrator
// (an amplitude read off a run at, e.g., MATLAB's default RelTol 1e-3 moves e by about 1e-4).
// The other reading, the amplitudes of the ansatz's harmonics (2 Omega for u, Omega for omega),
// gives 3.1e-3: the text did not measure that one.
TEST(LimitCycleError, Fig31MatchesTheTextWithPeakAmplitudes) {
  const Fig31 f;
  const LimitCycleError e = HarmonicBalanceError(*f.model, f.torque, f.cycle);
  EXPECT_NEAR(e.e_peak, 8.6e-3, 0.15e-3);
  EXPECT_NEAR(e.e_harmonic, 3.1e-3, 0.1e-3);
  // Both readings: e is small beside the coefficients, as the text says.
  EXPECT_LT(e.e_peak, 0.02 * f.cycle.C_w());
  // The simulated cycle's mean speed and omega amplitude are those of harmonic balance to 1 %.
  EXPECT_NEAR(e.simulated.u_c / f.cycle.u_c, 1.0, 0.01);
  EXPECT_NEAR(e.simulated.C_w_harmonic / f.cycle.C_w(), 1.0, 0.01);
}

// Settled and resolved: twice the settling and four times the samples change e by < 1e-7.
TEST(LimitCycleError, IsConvergedInSettlingAndSampling) {
  const Fig31 f;
  const LimitCycleError a = HarmonicBalanceError(*f.model, f.torque, f.cycle);
  LimitCycleErrorOptions more;
  more.settle_periods = 400;
  more.samples = 32768;
  const LimitCycleError b = HarmonicBalanceError(*f.model, f.torque, f.cycle, more);
  EXPECT_NEAR(a.e_peak, b.e_peak, 1e-7);
  EXPECT_NEAR(a.e_harmonic, b.e_harmonic, 1e-7);
}

TEST(LimitCycleError, BadOptionsAreParameterErrors) {
  const Fig31 f;
  LimitCycleErrorOptions bad;
  bad.settle_periods = 0;
  EXPECT_THROW(HarmonicBalanceError(*f.model, f.torque, f.cycle, bad), models::ParameterError);
  control::PeriodicTorque no_frequency{2.0, 0.0};
  EXPECT_THROW(HarmonicBalanceError(*f.model, no_frequency, f.cycle), models::ParameterError);
}

}  // namespace
}  // namespace sleigh::analysis
