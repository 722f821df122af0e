// The error e of (3.7) between a harmonic-balance limit cycle and the simulated one (Sec. 3.1):
//   e = sqrt((u_c - u_c*)^2 + (C_u - C_u*)^2 + (C_w - C_w*)^2),
// starred: the limit cycle "in the numerical simulation". u_c* is the period mean of u. The text
// calls C_u*, C_w* "the amplitude of u and omega on the limit cycle" without saying which, so
// both readings are measured: the harmonic of the ansatz (3.4)-(3.5), 2 Omega for u and Omega for
// omega (the projection on its cos and sin, what harmonic balance approximates), and half the
// peak-to-peak range. Its value for Fig. 3.1
// (A = 2, Omega = 1, the viscous sleigh's defaults) is e = 8.6e-3.
//
// The simulation: the model from its default initial state under tau = A sin(Omega t), settled
// for `settle_periods`, then sampled `samples` times over one more period (uniform samples of a
// periodic signal: the mean and the harmonic projections converge spectrally).
#pragma once

#include "sleigh/control/harmonic_balance.h"
#include "sleigh/control/periodic.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::analysis {

struct SimulatedCycle {
  double u_c = 0.0;                               // [m/s] period mean of u
  double C_u_harmonic = 0.0, C_w_harmonic = 0.0;  // amplitudes at 2 Omega (u) and Omega (omega)
  double C_u_peak = 0.0, C_w_peak = 0.0;          // (max - min) / 2 of u, omega
};

struct LimitCycleError {
  SimulatedCycle simulated;
  double e_harmonic = 0.0;  // (3.7) with the ansatz's harmonic amplitudes
  double e_peak = 0.0;      // (3.7) with half the peak-to-peak ranges
};

struct LimitCycleErrorOptions {
  int settle_periods = 200;
  int samples = 8192;  // the peaks to ~1e-8 (a sampled maximum is off by O(step^2))
  sim::IntegratorOptions integrator;
};

// `model`: a model whose first two velocities are u and omega (the viscous sleigh). Throws
// models::ParameterError for a bad torque or options, std::runtime_error when the integration
// fails.
LimitCycleError HarmonicBalanceError(const models::Model& model,
                                     const control::PeriodicTorque& torque,
                                     const control::SinCycle& cycle,
                                     const LimitCycleErrorOptions& options = {});

}  // namespace sleigh::analysis
