// The Chaplygin sleigh as a surrogate model (section 3.4, (3.13)): the sleigh parameters
// x = (delta = m b, m, c, alpha = I + m b^2) whose harmonic-balance limit cycle (3.6) best
// matches measured limit-cycle harmonics (u_c, A_u, B_u, A_w, B_w) of another system under the
// same forcing, by non-negative least squares: min 1/2 |C x - d|^2 subject to x >= 0.
//
// The rows of C are (3.6a), (3.6c), (3.6b)/2, (3.6e), (3.6d), each linear in x:
//   [A_w^2 + B_w^2,                0,            -2 u_c, 0          ]   d = 0
//   [B_w^2 - A_w^2,               -4 Omega A_u,  -2 B_u, 0          ]   d = 0
//   [A_w B_w,                      2 Omega B_u,  -A_u,   0          ]   d = 0
//   [A_u A_w + B_u B_w + 2 u_c B_w, 0,            0,     2 Omega A_w]   d = 2A (cos) | 0 (sin)
//   [B_u A_w - A_u B_w - 2 u_c A_w, 0,            0,     2 Omega B_w]   d = 0 (cos) | -2A (sin)
// The printed d = (0, 0, 0, 2A, 0) is the forcing tau = A cos(Omega t): re-deriving (3.6) for a
// cosine input moves the amplitude into the cos(Omega t) balance (3.6e) with a + sign. For the
// sine input of (3.6) the amplitude sits in (3.6d), d5 = -2A. We implement both.
// NNLS: Lawson and Hanson's active-set method.
#pragma once

#include <Eigen/Dense>

#include "sleigh/control/harmonic_balance.h"
#include "sleigh/control/periodic.h"

namespace sleigh::control {

struct SurrogateFit {
  double mb = 0.0, m = 0.0, c = 0.0, alpha = 0.0;  // x
  double b = 0.0, I = 0.0;                         // derived: b = mb/m, I = alpha - m b^2
  double residual = 0.0;                           // |C x - d|
  int iterations = 0;
  bool converged = false;
  std::string message;
};

// Harmonics of the measured limit cycle in the ansatz (3.4)-(3.5) under tau = A wave(Omega t).
SurrogateFit FitSurrogate(const SinCycle& harmonics, double A, double Omega,
                          Wave wave = Wave::kSin);

// min |C x - d| subject to x >= 0 (Lawson-Hanson). Exposed for tests.
Eigen::VectorXd SolveNonNegativeLeastSquares(const Eigen::MatrixXd& C, const Eigen::VectorXd& d,
                                             int* iterations = nullptr);

}  // namespace sleigh::control
