#include "sleigh/analysis/limit_cycle_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sleigh::analysis {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double Error(const control::SinCycle& hb, double u_c, double C_u, double C_w) {
  return std::sqrt(std::pow(hb.u_c - u_c, 2) + std::pow(hb.C_u() - C_u, 2) +
                   std::pow(hb.C_w() - C_w, 2));
}

}  // namespace

LimitCycleError HarmonicBalanceError(const models::Model& model,
                                     const control::PeriodicTorque& torque,
                                     const control::SinCycle& cycle,
                                     const LimitCycleErrorOptions& options) {
  control::Validate(torque);
  if (options.settle_periods < 1) throw models::ParameterError("settle_periods", "must be >= 1");
  if (options.samples < 16) throw models::ParameterError("samples", "must be >= 16");
  if (model.nv() < 2) throw models::ParameterError("model", "needs the velocities u and omega");
  const int iu = model.nq(), iw = model.nq() + 1;
  const double T = kTwoPi / torque.Omega;

  sim::Integrator integrator(model, options.integrator);
  integrator.Reset(0.0, models::InitialState(model, {}));
  auto tau = [&torque](double t, const double*) { return torque(t); };
  auto advance = [&](double t) {
    const sim::AdvanceResult r = integrator.AdvanceTo(t, tau);
    if (!r.ok())
      throw std::runtime_error(
          "integration failed at t = " + models::FormatValue(integrator.time()) + ": " + r.reason);
  };
  for (int k = 1; k <= options.settle_periods; ++k) advance(k * T);

  // One period on the settled cycle, phase Omega t from t0 = settle_periods T (a multiple of T).
  const double t0 = options.settle_periods * T;
  const int n = options.samples;
  double mean_u = 0.0, cu = 0.0, su = 0.0, cw = 0.0, sw = 0.0;
  double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
  double w_min = u_min, w_max = -u_min;
  for (int k = 1; k <= n; ++k) {
    const double t = t0 + k * T / n;
    advance(t);
    const double u = integrator.state()[iu], w = integrator.state()[iw];
    const double phase = torque.Omega * (t - t0);  // u's harmonic is 2 Omega t, omega's Omega t
    mean_u += u;
    cu += u * std::cos(2.0 * phase), su += u * std::sin(2.0 * phase);
    cw += w * std::cos(phase), sw += w * std::sin(phase);
    u_min = std::min(u_min, u), u_max = std::max(u_max, u);
    w_min = std::min(w_min, w), w_max = std::max(w_max, w);
  }
  LimitCycleError out;
  SimulatedCycle& s = out.simulated;
  s.u_c = mean_u / n;
  s.C_u_harmonic = 2.0 / n * std::hypot(cu, su);
  s.C_w_harmonic = 2.0 / n * std::hypot(cw, sw);
  s.C_u_peak = 0.5 * (u_max - u_min);
  s.C_w_peak = 0.5 * (w_max - w_min);
  out.e_harmonic = Error(cycle, s.u_c, s.C_u_harmonic, s.C_w_harmonic);
  out.e_peak = Error(cycle, s.u_c, s.C_u_peak, s.C_w_peak);
  return out;
}

}  // namespace sleigh::analysis
