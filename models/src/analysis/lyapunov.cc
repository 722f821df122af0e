#include "sleigh/analysis/lyapunov.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "sleigh/models/params.h"

namespace sleigh::analysis {
namespace {

using Eigen::MatrixXd;

// A catalogue model as a DifferentiableSystem, tau = 0.
class ModelSystem final : public DifferentiableSystem {
 public:
  explicit ModelSystem(const models::Model& model) : model_(model) {}
  int size() const override { return model_.nx(); }
  bool Rhs(double, const double* x, double* x_dot) const override {
    return model_.Derivatives(x, 0.0, x_dot, nullptr);
  }
  bool Jacobian(double, const double* x, double* jac) const override {
    return model_.StateJacobian(x, 0.0, jac, nullptr);
  }

 private:
  const models::Model& model_;
};

// z = [x (n); Y (m x k, column-major); int tr J_cc dt], the flow with its variational equations.
class TangentFlow final : public sim::OdeSystem {
 public:
  TangentFlow(const DifferentiableSystem& f, const std::vector<int>& c, int k)
      : f_(f),
        c_(c),
        n_(f.size()),
        m_(static_cast<int>(c.size())),
        k_(k),
        jac_(n_, n_),
        jac_cc_(m_, m_) {}
  int size() const override { return n_ + m_ * k_ + 1; }
  bool Rhs(double t, const double* z, double* z_dot) const override {
    if (!f_.Rhs(t, z, z_dot) || !f_.Jacobian(t, z, jac_.data())) return false;
    for (int b = 0; b < m_; ++b)
      for (int a = 0; a < m_; ++a) jac_cc_(a, b) = jac_(c_[a], c_[b]);
    const Eigen::Map<const MatrixXd> Y(z + n_, m_, k_);
    Eigen::Map<MatrixXd> Y_dot(z_dot + n_, m_, k_);
    Y_dot.noalias() = jac_cc_ * Y;
    z_dot[n_ + m_ * k_] = jac_cc_.trace();
    return true;
  }

 private:
  const DifferentiableSystem& f_;
  const std::vector<int>& c_;
  int n_, m_, k_;
  mutable MatrixXd jac_, jac_cc_;  // scratch, allocated once
};

void Validate(const DifferentiableSystem& system, const std::vector<double>& x0,
              const LyapunovOptions& o) {
  using models::ParameterError;
  const int n = system.size();
  if (static_cast<int>(x0.size()) != n)
    throw ParameterError("x0", "needs " + std::to_string(n) + " entries");
  if (!(std::isfinite(o.transient) && o.transient >= 0.0))
    throw ParameterError("transient", "must be >= 0");
  if (!(std::isfinite(o.duration) && o.duration > 0.0))
    throw ParameterError("duration", "must be > 0");
  if (!(std::isfinite(o.qr_interval) && o.qr_interval > 0.0 && o.qr_interval <= o.duration))
    throw ParameterError("qr_interval", "must be in (0, duration]");
  if (!(std::isfinite(o.record_interval) && o.record_interval >= 0.0))
    throw ParameterError("record_interval", "must be >= 0 (0 = duration / 200)");
  if (o.duration / o.qr_interval > 1e9) throw ParameterError("qr_interval", "too many QR steps");
  std::vector<bool> seen(n, false);
  for (int c : o.coordinates) {
    if (c < 0 || c >= n) throw ParameterError("coordinates", "index out of range");
    if (seen[c]) throw ParameterError("coordinates", "repeated index");
    seen[c] = true;
  }
  for (int c : o.wrapped)
    if (c < 0 || c >= n) throw ParameterError("wrapped", "index out of range");
  const int m = o.coordinates.empty() ? n : static_cast<int>(o.coordinates.size());
  if (o.count < 0 || o.count > m)
    throw ParameterError("count", "must be in [0, " + std::to_string(m) + "] (0 = all)");
  sim::Validate(o.integrator);
}

void Wrap(const std::vector<int>& wrapped, double* x) {
  for (int i : wrapped) x[i] = models::WrapAngle(x[i]);
}

void Advance(sim::Integrator& integrator, double t) {
  const sim::AdvanceResult r = integrator.AdvanceTo(t);
  if (!r.ok())
    throw std::runtime_error("integration failed at t = " + std::to_string(integrator.time()) +
                             ": " + r.reason);
}

// Throws unless d f_c / d x_j = 0 for every j outside c (relative 1e-9 of the block's scale:
// exact zeros up to the round-off of the AutoDiff sums).
void CheckClosed(const DifferentiableSystem& system, double t, const double* x,
                 const std::vector<int>& c, MatrixXd* jac) {
  const int n = system.size();
  if (!system.Jacobian(t, x, jac->data()))
    throw std::runtime_error("the Jacobian is not finite at t = " + std::to_string(t));
  std::vector<bool> in(n, false);
  for (int i : c) in[i] = true;
  double scale = 1.0, leak = 0.0;
  int leak_row = -1, leak_col = -1;
  for (int a : c)
    for (int j = 0; j < n; ++j) {
      const double v = std::abs((*jac)(a, j));
      if (in[j])
        scale = std::max(scale, v);
      else if (v > leak)
        leak = v, leak_row = a, leak_col = j;
    }
  if (leak > 1e-9 * scale)
    throw std::runtime_error("the coordinates are not a closed subsystem: d f_" +
                             std::to_string(leak_row) + " / d x_" + std::to_string(leak_col) +
                             " = " + std::to_string(leak) + " at t = " + std::to_string(t));
}

}  // namespace

LyapunovResult LyapunovSpectrum(const DifferentiableSystem& system, const std::vector<double>& x0,
                                const LyapunovOptions& options) {
  Validate(system, x0, options);
  const int n = system.size();
  std::vector<int> c = options.coordinates;
  if (c.empty())
    for (int i = 0; i < n; ++i) c.push_back(i);
  const int m = static_cast<int>(c.size());
  const int k = options.count == 0 ? m : options.count;
  const double dt = options.qr_interval;
  MatrixXd jac(n, n);

  // The transient, in chunks of 100 Delta t so the wrapped angles stay small.
  sim::Integrator plain(system, options.integrator);
  std::vector<double> x = x0;
  Wrap(options.wrapped, x.data());
  plain.Reset(0.0, x);
  for (double t = 0.0; t < options.transient;) {
    t = std::min(options.transient, t + 100.0 * dt);
    Advance(plain, t);
    x.assign(plain.state(), plain.state() + n);
    Wrap(options.wrapped, x.data());
    plain.Reset(t, x);
  }
  CheckClosed(system, options.transient, x.data(), c, &jac);

  // z = [x; Y; 0] with Y a random orthonormal frame (fixed seed).
  TangentFlow flow(system, c, k);
  std::vector<double> z(flow.size(), 0.0);
  std::copy(x.begin(), x.end(), z.begin());
  {
    std::mt19937 rng(options.seed);
    std::normal_distribution<double> normal;
    MatrixXd G(m, k);
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < m; ++i) G(i, j) = normal(rng);
    Eigen::Map<MatrixXd>(z.data() + n, m, k) =
        Eigen::HouseholderQR<MatrixXd>(G).householderQ() * MatrixXd::Identity(m, k);
  }
  sim::Integrator tangent(flow, options.integrator);
  tangent.Reset(options.transient, z);

  LyapunovResult result;
  result.coordinates = c;
  std::vector<double> log_sum(k, 0.0);
  double trace_integral = 0.0;
  const long steps = static_cast<long>(std::ceil(options.duration / dt - 1e-9));
  const double record =
      options.record_interval > 0.0 ? options.record_interval : options.duration / 200.0;
  double next_record = record;
  MatrixXd Q(m, k);
  for (long s = 1; s <= steps; ++s) {
    const double elapsed = std::min(options.duration, s * dt);
    const double t = options.transient + elapsed;
    Advance(tangent, t);
    std::copy(tangent.state(), tangent.state() + flow.size(), z.begin());

    // Y = Q R; R_jj > 0 by flipping Q's columns.
    const Eigen::Map<const MatrixXd> Y(z.data() + n, m, k);
    const Eigen::HouseholderQR<MatrixXd> qr(Y);
    Q = qr.householderQ() * MatrixXd::Identity(m, k);
    for (int j = 0; j < k; ++j) {
      const double r = qr.matrixQR()(j, j);
      if (!(std::abs(r) > 0.0) || !std::isfinite(r))
        throw std::runtime_error("tangent vector " + std::to_string(j) + " collapsed at t = " +
                                 std::to_string(t) + " (shorten qr_interval)");
      log_sum[j] += std::log(std::abs(r));
      if (r < 0.0) Q.col(j) = -Q.col(j);
    }
    trace_integral += z[n + m * k];
    CheckClosed(system, t, z.data(), c, &jac);

    Eigen::Map<MatrixXd>(z.data() + n, m, k) = Q;
    z[n + m * k] = 0.0;
    Wrap(options.wrapped, z.data());
    tangent.Reset(t, z);

    if (elapsed >= next_record - 1e-9 * dt || s == steps) {
      result.record_times.push_back(elapsed);
      std::vector<double> now(k);
      for (int j = 0; j < k; ++j) now[j] = log_sum[j] / elapsed;
      result.record_exponents.push_back(now);
      while (next_record <= elapsed + 1e-9 * dt) next_record += record;
    }
    result.steps = s;
    result.time = elapsed;
  }

  for (int j = 0; j < k; ++j) result.exponents.push_back(log_sum[j] / result.time);
  result.sum = k == m ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  if (k == m)
    for (double l : result.exponents) result.sum += l;
  result.mean_divergence = trace_integral / result.time;
  result.x_end.assign(z.begin(), z.begin() + n);
  return result;
}

LyapunovResult LyapunovSpectrum(const models::Model& model, const std::vector<double>& x0,
                                const LyapunovOptions& options) {
  LyapunovOptions o = options;
  if (o.coordinates.empty())
    for (int i = 3; i < model.nx(); ++i) o.coordinates.push_back(i);
  if (o.wrapped.empty()) {
    const auto& info = model.info();
    for (int i = 0; i < model.nq(); ++i)
      if (info.q[i].periodic) o.wrapped.push_back(i);
  }
  const ModelSystem system(model);
  return LyapunovSpectrum(system, x0, o);
}

}  // namespace sleigh::analysis
