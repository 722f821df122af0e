#include "sleigh/sim/newton.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace sleigh::sim {
namespace {

void Check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("KINSOL setup failed in ") + call);
}

// Everything KINSOL needs for one solve; released in reverse order.
struct Kinsol {
  SUNContext context = nullptr;
  N_Vector z = nullptr, scale = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  const ResidualFn* residual = nullptr;
  int n = 0;
  std::vector<double> jacobian;  // scratch for the Jacobian callback
  std::string last_error;

  ~Kinsol() {
    if (mem != nullptr) KINFree(&mem);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (scale != nullptr) N_VDestroy(scale);
    if (z != nullptr) N_VDestroy(z);
    if (context != nullptr) SUNContext_Free(&context);
  }

  // KINSOL callbacks: C frames, so no exception may cross them (-1: unrecoverable).
  static int Residual(N_Vector z, N_Vector f, void* user) noexcept {
    try {
      auto* self = static_cast<Kinsol*>(user);
      double* fv = N_VGetArrayPointer(f);
      if (!(*self->residual)(N_VGetArrayPointer(z), fv, nullptr)) return 1;  // recoverable
      for (int i = 0; i < self->n; ++i)
        if (!std::isfinite(fv[i])) return 1;
      return 0;
    } catch (...) {
      return -1;
    }
  }

  static int Jacobian(N_Vector z, N_Vector /*f*/, SUNMatrix J, void* user, N_Vector tmp1,
                      N_Vector /*tmp2*/) noexcept {
    try {
      auto* self = static_cast<Kinsol*>(user);
      self->jacobian.resize(static_cast<size_t>(self->n) * self->n);
      if (!(*self->residual)(N_VGetArrayPointer(z), N_VGetArrayPointer(tmp1),
                             self->jacobian.data()))
        return 1;
      for (int j = 0; j < self->n; ++j) {
        double* column = SUNDenseMatrix_Column(J, j);
        for (int i = 0; i < self->n; ++i) column[i] = self->jacobian[i + self->n * j];
      }
      return 0;
    } catch (...) {
      return -1;
    }
  }

  static void OnError(int, const char*, const char* function, char* msg, void* user) noexcept {
    try {
      static_cast<Kinsol*>(user)->last_error = std::string(function) + ": " + msg;
    } catch (...) {
    }
  }
};

}  // namespace

NewtonResult SolveNewton(const ResidualFn& residual, std::vector<double>* z, bool has_jacobian,
                         const NewtonOptions& options) {
  NewtonResult result;
  const int n = static_cast<int>(z->size());
  Kinsol k;
  k.n = n;
  k.residual = &residual;
  Check(SUNContext_Create(nullptr, &k.context), "SUNContext_Create");
  k.z = N_VNew_Serial(n, k.context);
  k.scale = N_VNew_Serial(n, k.context);
  if (k.z == nullptr || k.scale == nullptr) throw std::runtime_error("KINSOL: out of memory");
  for (int i = 0; i < n; ++i) N_VGetArrayPointer(k.z)[i] = (*z)[i];
  N_VConst(1.0, k.scale);
  k.mem = KINCreate(k.context);
  if (k.mem == nullptr) throw std::runtime_error("KINSOL: KINCreate failed");
  Check(KINSetErrHandlerFn(k.mem, &Kinsol::OnError, &k), "KINSetErrHandlerFn");
  Check(KINInit(k.mem, &Kinsol::Residual, k.z), "KINInit");
  Check(KINSetUserData(k.mem, &k), "KINSetUserData");
  k.matrix = SUNDenseMatrix(n, n, k.context);
  k.ls = SUNLinSol_Dense(k.z, k.matrix, k.context);
  if (k.matrix == nullptr || k.ls == nullptr) throw std::runtime_error("KINSOL: dense solver");
  Check(KINSetLinearSolver(k.mem, k.ls, k.matrix), "KINSetLinearSolver");
  if (has_jacobian) Check(KINSetJacFn(k.mem, &Kinsol::Jacobian), "KINSetJacFn");
  Check(KINSetFuncNormTol(k.mem, options.residual_tolerance), "KINSetFuncNormTol");
  Check(KINSetScaledStepTol(k.mem, options.step_tolerance), "KINSetScaledStepTol");
  Check(KINSetNumMaxIters(k.mem, options.max_iterations), "KINSetNumMaxIters");
  Check(KINSetMaxSetupCalls(k.mem, 1), "KINSetMaxSetupCalls");  // exact Newton: fresh Jacobian
  const int flag =
      KINSol(k.mem, k.z, options.line_search ? KIN_LINESEARCH : KIN_NONE, k.scale, k.scale);
  long iterations = 0;
  KINGetNumNonlinSolvIters(k.mem, &iterations);
  for (int i = 0; i < n; ++i) (*z)[i] = N_VGetArrayPointer(k.z)[i];

  // Report the max-norm of F at the answer, whatever KINSOL's internal scaling.
  std::vector<double> f(n);
  double norm = INFINITY;
  if (residual(z->data(), f.data(), nullptr)) {
    norm = 0.0;
    for (double v : f) norm = std::max(norm, std::abs(v));
  }
  result.iterations = static_cast<int>(iterations);
  result.flag = flag;
  result.residual_norm = norm;
  result.converged = flag >= 0 && std::isfinite(norm) && norm <= 10.0 * options.residual_tolerance;
  if (!result.converged) {
    char* name = KINGetReturnFlagName(flag);
    result.reason = std::string(name != nullptr ? name : "KIN_UNKNOWN");
    std::free(name);
    if (flag >= 0) result.reason += " with residual " + std::to_string(norm);
    if (!k.last_error.empty()) result.reason += ": " + k.last_error;
  }
  return result;
}

}  // namespace sleigh::sim
