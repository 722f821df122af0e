#include "sleigh/control/surrogate_fit.h"

#include <cmath>
#include <limits>

namespace sleigh::control {

Eigen::VectorXd SolveNonNegativeLeastSquares(const Eigen::MatrixXd& C, const Eigen::VectorXd& d,
                                             int* iterations) {
  const int n = static_cast<int>(C.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);  // P: free variables; the rest are held at 0
  const double tol = 1e-12 * std::max(1.0, C.norm() * std::max(1.0, d.norm()));
  int it = 0;
  auto solve_passive = [&](Eigen::VectorXd* z) {
    std::vector<int> idx;
    for (int j = 0; j < n; ++j)
      if (passive[j]) idx.push_back(j);
    Eigen::MatrixXd Cp(C.rows(), idx.size());
    for (size_t k = 0; k < idx.size(); ++k) Cp.col(k) = C.col(idx[k]);
    const Eigen::VectorXd zp = Cp.colPivHouseholderQr().solve(d);
    z->setZero(n);
    for (size_t k = 0; k < idx.size(); ++k) (*z)(idx[k]) = zp(k);
  };
  for (; it < 10 * n + 10; ++it) {
    const Eigen::VectorXd w = C.transpose() * (d - C * x);  // negative gradient
    int best = -1;
    double wmax = tol;
    for (int j = 0; j < n; ++j)
      if (!passive[j] && w(j) > wmax) wmax = w(j), best = j;
    if (best < 0) break;  // KKT: every held variable has a non-positive gradient component
    passive[best] = true;
    while (true) {
      Eigen::VectorXd z;
      solve_passive(&z);
      bool feasible = true;
      for (int j = 0; j < n; ++j)
        if (passive[j] && z(j) <= 0.0) feasible = false;
      if (feasible) {
        x = z;
        break;
      }
      // Step from x towards z until the first passive variable hits zero; release it.
      double step = 1.0;
      for (int j = 0; j < n; ++j)
        if (passive[j] && z(j) <= 0.0) step = std::min(step, x(j) / (x(j) - z(j)));
      x += step * (z - x);
      for (int j = 0; j < n; ++j)
        if (passive[j] && x(j) <= tol) passive[j] = false, x(j) = 0.0;
    }
  }
  if (iterations != nullptr) *iterations = it;
  return x;
}

SurrogateFit FitSurrogate(const SinCycle& h, double A, double Omega, Wave wave) {
  models::RequireFinite("A", A);
  models::RequirePositive("Omega", Omega);
  for (double v : {h.u_c, h.A_u, h.B_u, h.A_w, h.B_w}) models::RequireFinite("harmonics", v);
  Eigen::MatrixXd C(5, 4);
  C << h.A_w * h.A_w + h.B_w * h.B_w, 0.0, -2.0 * h.u_c, 0.0,                              //
      h.B_w * h.B_w - h.A_w * h.A_w, -4.0 * Omega * h.A_u, -2.0 * h.B_u, 0.0,              //
      h.A_w * h.B_w, 2.0 * Omega * h.B_u, -h.A_u, 0.0,                                     //
      h.A_u * h.A_w + h.B_u * h.B_w + 2.0 * h.u_c * h.B_w, 0.0, 0.0, 2.0 * Omega * h.A_w,  //
      h.B_u * h.A_w - h.A_u * h.B_w - 2.0 * h.u_c * h.A_w, 0.0, 0.0, 2.0 * Omega * h.B_w;
  Eigen::VectorXd d = Eigen::VectorXd::Zero(5);
  if (wave == Wave::kCos)
    d(3) = 2.0 * A;
  else
    d(4) = -2.0 * A;
  SurrogateFit fit;
  const Eigen::VectorXd x = SolveNonNegativeLeastSquares(C, d, &fit.iterations);
  fit.mb = x(0), fit.m = x(1), fit.c = x(2), fit.alpha = x(3);
  fit.residual = (C * x - d).norm();
  fit.converged = fit.m > 0.0;
  if (fit.converged) {
    fit.b = fit.mb / fit.m;
    fit.I = fit.alpha - fit.m * fit.b * fit.b;
  } else {
    fit.message = "the best non-negative fit has m = 0: the harmonics are not those of a sleigh";
  }
  return fit;
}

}  // namespace sleigh::control
