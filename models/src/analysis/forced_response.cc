#include "sleigh/analysis/forced_response.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sleigh::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTwoPi = 6.283185307179586476925286766559;

}  // namespace

QuadratureModel::QuadratureModel(const models::Model& inner) : inner_(inner), info_(inner.info()) {
  info_.v.push_back({"int_P", "J", false, "work of the input, int tau B^T q_dot dt"});
  info_.v.push_back({"int_P_pos", "J", false, "positive work of the input, int max(P, 0) dt"});
  for (const auto& name : inner.StateNames())
    info_.v.push_back({"int_" + name, "", false, "time integral of " + name});
}

bool QuadratureModel::Derivatives(const double* x, double tau, double* xdot, double* lambda) const {
  const int nx = inner_.nx();
  if (!inner_.Derivatives(x, tau, xdot, lambda)) return false;
  xdot[nx] = inner_.InputPower(x, tau);
  xdot[nx + 1] = std::max(xdot[nx], 0.0);
  for (int i = 0; i < nx; ++i) xdot[nx + kQuadratures + i] = x[i];
  return std::isfinite(xdot[nx]);
}

double QuadratureModel::EnergyGradient(const double* x, double* gradient) const {
  const int nx = inner_.nx();
  for (int i = nx; i < 2 * nx + kQuadratures; ++i) gradient[i] = 0.0;
  return inner_.EnergyGradient(x, gradient);
}

std::vector<double> QuadratureModel::DefaultInitialState() const {
  return Augment(inner_.DefaultInitialState());
}

std::vector<double> QuadratureModel::Augment(const std::vector<double>& x0) const {
  std::vector<double> x = x0;
  x.resize(2 * inner_.nx() + kQuadratures, 0.0);
  return x;
}

double TotalMass(const models::Model& model, const std::vector<double>& x) {
  std::vector<double> unit = x;
  for (int i = model.nq(); i < model.nx(); ++i) unit[i] = 0.0;
  unit[model.nq()] = 1.0;  // u, the first reduced velocity
  return 2.0 * model.KineticEnergy(unit.data());
}

EfficiencyMeter::EfficiencyMeter(const QuadratureModel& model, double t0, double period)
    : model_(model), t0_(t0), period_(period) {
  models::RequirePositive("period", period);
}

bool EfficiencyMeter::Add(double t, const double* x_aug) {
  const int nx = model_.inner().nx();
  const int nq = nx + QuadratureModel::kQuadratures;
  const double* q = x_aug + nx;  // W, W+, X_0 .. X_{nx-1}
  if (!started_) {
    mass_ = TotalMass(model_.inner(), std::vector<double>(x_aug, x_aug + nx));
    started_ = true;
    // The first boundary at or after the first sample; a window that began earlier is skipped.
    next_ = static_cast<int>(std::ceil((t - t0_) / period_ - 1e-9));
    if (std::abs(t - (t0_ + next_ * period_)) <= 1e-9 * period_) {
      q_boundary_.assign(q, q + nq);
      ++next_;
    }
    t_prev_ = t;
    q_prev_.assign(q, q + nq);
    return false;
  }
  bool closed = false;
  while (t >= t0_ + next_ * period_ - 1e-9 * period_) {
    const double tb = t0_ + next_ * period_;
    const double f = t > t_prev_ ? std::min(1.0, (tb - t_prev_) / (t - t_prev_)) : 1.0;
    std::vector<double> at(nq);
    for (int i = 0; i < nq; ++i) at[i] = q_prev_[i] + f * (q[i] - q_prev_[i]);
    if (!q_boundary_.empty()) {
      before_ = last_;
      last_.resize(nq);
      for (int i = 0; i < nq; ++i) last_[i] = at[i] - q_boundary_[i];
      ++completed_;
      closed = true;
    }
    q_boundary_ = at;
    ++next_;
  }
  t_prev_ = t;
  q_prev_.assign(q, q + nq);
  return closed;
}

// Window integrals: [0] W, [1] W+, [2 + i] X_i (x, y, theta at i = 0, 1, 2).
constexpr int kX = QuadratureModel::kQuadratures, kY = kX + 1, kTheta = kX + 2;

double EfficiencyMeter::InputEnergy() const { return completed_ >= 1 ? last_[0] : kNaN; }
double EfficiencyMeter::PositiveInputEnergy() const { return completed_ >= 1 ? last_[1] : kNaN; }

double EfficiencyMeter::Mean(int i) const {
  return completed_ >= 1 ? last_[kX + i] / period_ : kNaN;
}

double EfficiencyMeter::TurnRate() const {
  if (completed_ < 2) return kNaN;
  return (last_[kTheta] - before_[kTheta]) / (period_ * period_);
}

double EfficiencyMeter::Speed() const {
  if (completed_ < 2) return kNaN;
  const double T = period_;
  const double dx = (last_[kX] - before_[kX]) / T, dy = (last_[kY] - before_[kY]) / T;
  const double th_last = last_[kTheta] / T, th_before = before_[kTheta] / T;
  const double half = 0.5 * (th_last - th_before);
  const double arc_over_chord = std::abs(half) < 1e-9 ? 1.0 : half / std::sin(half);
  const double v = std::hypot(dx, dy) * arc_over_chord / T;
  const double heading = 0.5 * (th_last + th_before);
  return dx * std::cos(heading) + dy * std::sin(heading) >= 0.0 ? v : -v;
}

double EfficiencyMeter::Efficiency() const {
  const double v = Speed(), E = InputEnergy();
  return std::isfinite(v) && std::isfinite(E) ? 0.5 * mass_ * v * v / E : kNaN;
}

double EfficiencyMeter::PositiveEfficiency() const {
  const double v = Speed(), E = PositiveInputEnergy();
  return std::isfinite(v) && std::isfinite(E) ? 0.5 * mass_ * v * v / E : kNaN;
}

ForcedResponse MeasureForcedResponse(const models::Model& model,
                                     const control::PeriodicTorque& torque,
                                     const std::vector<double>& x0,
                                     const ForcedResponseOptions& options) {
  control::Validate(torque);
  models::RequireNonNegative("settle_time", options.settle_time);
  if (options.settle_periods < 0) throw models::ParameterError("settle_periods", "must be >= 0");
  if (options.measure_periods < 1) throw models::ParameterError("measure_periods", "must be >= 1");
  if (static_cast<int>(x0.size()) != model.nx())
    throw models::ParameterError("x0", "needs " + std::to_string(model.nx()) + " entries");
  const int nx = model.nx(), N = options.measure_periods;
  const double T = kTwoPi / torque.Omega;
  ForcedResponse out;
  out.t_start = std::max(T, options.settle_time + options.settle_periods * T);
  out.mass = TotalMass(model, x0);

  const QuadratureModel quad(model);
  sim::Integrator integrator(quad, options.integrator);
  integrator.Reset(0.0, quad.Augment(x0));
  auto tau = [&torque](double t, const double*) { return torque(t); };
  auto advance = [&](double t) {
    const sim::AdvanceResult r = integrator.AdvanceTo(t, tau);
    if (!r.ok())
      out.reason =
          "integration failed at t = " + models::FormatValue(integrator.time()) + ": " + r.reason;
    return r.ok();
  };
  // Settle in steps of at most one period (the per-call step budget stays per period).
  const double t_reference = out.t_start - T;
  for (double t = T; t < t_reference; t += T)
    if (!advance(t)) return out;
  if (t_reference > 0.0 && !advance(t_reference)) return out;

  EfficiencyMeter meter(quad, t_reference, T);
  meter.Add(integrator.time(), integrator.state());
  std::vector<double> start_integrals;
  double speed = 0.0, turn = 0.0;
  for (int k = 1; k <= N + 1; ++k) {
    if (!advance(t_reference + k * T)) return out;
    meter.Add(integrator.time(), integrator.state());
    if (k == 1)
      start_integrals.assign(integrator.state() + nx,
                             integrator.state() + 2 * nx + QuadratureModel::kQuadratures);
    if (k >= 2) speed += meter.Speed(), turn += meter.TurnRate();
  }
  const double* q_end = integrator.state() + nx;
  out.speed = speed / N;
  out.turn_rate = turn / N;
  out.input_energy = (q_end[0] - start_integrals[0]) / N;
  out.efficiency = 0.5 * out.mass * out.speed * out.speed / out.input_energy;
  out.positive_input_energy = (q_end[1] - start_integrals[1]) / N;
  out.positive_efficiency = 0.5 * out.mass * out.speed * out.speed / out.positive_input_energy;
  out.means.resize(nx);
  for (int i = 0; i < nx; ++i) out.means[i] = (q_end[kX + i] - start_integrals[kX + i]) / (N * T);
  out.final_state.assign(integrator.state(), integrator.state() + nx);
  out.ok = true;
  return out;
}

}  // namespace sleigh::analysis
