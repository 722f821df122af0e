// KINSOL adapter: solves F(z) = 0 for small dense systems (harmonic balance, shooting) with
// Newton's method and a line search. The Jacobian comes from the caller (AutoDiff, see
// WithAutoDiffJacobian) or, when the caller has none, from KINSOL's difference quotients.
// Solves allocate (they run at goal changes, not in the integration loop).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

namespace sleigh::sim {

struct NewtonOptions {
  double residual_tolerance = 1e-11;  // stop when max_i |F_i| <= this
  double step_tolerance = 1e-14;      // stop when the scaled step is below this
  int max_iterations = 100;
  bool line_search = true;
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  double residual_norm = 0.0;  // max-norm of F at the returned z
  int flag = 0;                // KINSOL return flag
  std::string reason;          // KINSOL's flag name (and message) when not converged
};

// F(z, f, jacobian): fills f (size n); when `jacobian` is not null, also fills the n x n
// Jacobian column-major (jacobian[i + n j] = dF_i / dz_j). Returns false when F is not defined
// at z (KINSOL then shortens the step).
using ResidualFn = std::function<bool(const double* z, double* f, double* jacobian)>;

// Solves in place from the initial guess in *z. `has_jacobian` false: KINSOL differences F.
NewtonResult SolveNewton(const ResidualFn& residual, std::vector<double>* z, bool has_jacobian,
                         const NewtonOptions& options = {});

// Adapts a residual templated on the scalar type, `bool f(const T* z, T* out)` with N inputs
// and N outputs, into a ResidualFn whose Jacobian is computed by forward AutoDiff. The
// derivative vector has the fixed size N, so constants inside f (T(2.0)) carry zero
// derivatives of the right size and nothing allocates per evaluation.
template <int N, class F>
ResidualFn WithAutoDiffJacobian(F f) {
  return [f](const double* z, double* out, double* jacobian) -> bool {
    if (jacobian == nullptr) return f(z, out);
    using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;
    AD za[N], fa[N];
    for (int j = 0; j < N; ++j) za[j] = AD(z[j], Eigen::Matrix<double, N, 1>::Unit(j));
    if (!f(static_cast<const AD*>(za), static_cast<AD*>(fa))) return false;
    for (int i = 0; i < N; ++i) {
      out[i] = fa[i].value();
      for (int j = 0; j < N; ++j) jacobian[i + N * j] = fa[i].derivatives()(j);
    }
    return true;
  };
}

}  // namespace sleigh::sim
