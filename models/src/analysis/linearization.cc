#include "sleigh/analysis/linearization.h"

#include <algorithm>
#include <cmath>

namespace sleigh::analysis {

std::vector<double> ReducedState(const std::vector<double>& x) {
  return std::vector<double>(x.begin() + kPoseSize, x.end());
}

std::vector<double> FullState(const std::vector<double>& z) {
  std::vector<double> x(kPoseSize, 0.0);
  x.insert(x.end(), z.begin(), z.end());
  return x;
}

bool ReducedRates(const models::Model& model, const std::vector<double>& x, double tau,
                  Eigen::VectorXd* f) {
  const int nx = model.nx(), n = nx - kPoseSize;
  std::vector<double> xdot(nx);
  if (!model.Derivatives(x.data(), tau, xdot.data(), nullptr)) return false;
  *f = Eigen::Map<const Eigen::VectorXd>(xdot.data() + kPoseSize, n);
  return true;
}

bool ReducedJacobian(const models::Model& model, const std::vector<double>& x, double tau,
                     Eigen::MatrixXd* jacobian, Eigen::VectorXd* dfdtau) {
  const int nx = model.nx(), n = nx - kPoseSize;
  Eigen::MatrixXd full(nx, nx);
  Eigen::VectorXd full_tau(nx);
  if (!model.StateJacobian(x.data(), tau, full.data(), full_tau.data())) return false;
  *jacobian = full.bottomRightCorner(n, n);
  if (dfdtau != nullptr) *dfdtau = full_tau.tail(n);
  return true;
}

double ReducedEnergyGradient(const models::Model& model, const std::vector<double>& x,
                             Eigen::VectorXd* gradient) {
  const int nx = model.nx();
  Eigen::VectorXd full(nx);
  const double E = model.EnergyGradient(x.data(), full.data());
  *gradient = full.tail(nx - kPoseSize);
  return E;
}

Eigen::MatrixXd RestrictToLevel(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& normal) {
  // Householder QR of the normal: the last n - 1 columns of Q span its orthogonal complement.
  const int n = static_cast<int>(normal.size());
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(normal).householderQ();
  const Eigen::MatrixXd P = Q.rightCols(n - 1);
  return P.transpose() * jacobian * P;
}

Eigen::MatrixXd EliminateAlongLevel(const Eigen::MatrixXd& jacobian,
                                    const Eigen::VectorXd& gradient, int k) {
  const int n = static_cast<int>(gradient.size());
  std::vector<int> keep;
  for (int i = 0; i < n; ++i)
    if (i != k) keep.push_back(i);
  Eigen::MatrixXd J_R(n - 1, n - 1);
  for (int r = 0; r < n - 1; ++r)
    for (int c = 0; c < n - 1; ++c)
      J_R(r, c) =
          jacobian(keep[r], keep[c]) - jacobian(keep[r], k) * gradient(keep[c]) / gradient(k);
  return J_R;
}

Spectrum Classify(const Eigen::MatrixXd& jacobian, double tolerance) {
  Spectrum s;
  if (jacobian.rows() == 0) {
    s.stability = "non-hyperbolic";
    s.type = "non-hyperbolic";
    return s;
  }
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(jacobian, false).eigenvalues();
  s.eigenvalues.assign(ev.data(), ev.data() + ev.size());
  std::sort(s.eigenvalues.begin(), s.eigenvalues.end(),
            [](const std::complex<double>& a, const std::complex<double>& b) {
              return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
            });
  s.sigma = s.eigenvalues.front().real();
  int stable = 0, complex_count = 0;
  for (const auto& l : s.eigenvalues) {
    if (l.real() > tolerance)
      ++s.unstable;
    else if (l.real() < -tolerance)
      ++stable;
    else
      ++s.neutral;
    if (std::abs(l.imag()) > tolerance) ++complex_count;
  }
  s.complex_pairs = complex_count / 2;
  const bool focus = s.complex_pairs > 0;
  if (s.neutral > 0) {
    s.stability = "non-hyperbolic";
    s.type = (s.neutral == static_cast<int>(s.eigenvalues.size()) && focus) ? "centre"
                                                                            : "non-hyperbolic";
  } else if (s.unstable == 0) {
    s.stability = "stable";
    s.type = focus ? "stable focus" : "stable node";
  } else {
    s.stability = "unstable";
    s.type = stable == 0 ? (focus ? "unstable focus" : "unstable node")
                         : "saddle (" + std::to_string(s.unstable) + " unstable)";
  }
  return s;
}

Motion ClassifyMotion(const models::Model& model, const std::vector<double>& x, double tau,
                      double tolerance) {
  std::vector<double> at_origin = x, xdot(model.nx());
  at_origin[0] = at_origin[1] = at_origin[2] = 0.0;
  Motion m;
  if (!model.Derivatives(at_origin.data(), tau, xdot.data(), nullptr)) {
    m.kind = "undefined";
    return m;
  }
  m.speed = std::hypot(xdot[0], xdot[1]);
  m.turn_rate = xdot[2];
  if (std::abs(m.turn_rate) > tolerance) {
    m.kind = "circle";
    m.radius = m.speed / std::abs(m.turn_rate);
  } else {
    m.kind = m.speed > tolerance ? "line" : "rest";
  }
  return m;
}

}  // namespace sleigh::analysis
