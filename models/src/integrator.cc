#include "sleigh/sim/integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace sleigh::sim {
namespace {

// The one checked-call helper for setup: SUNDIALS calls return a flag < 0 on failure.
void Check(int flag, const char* call) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE setup failed in ") + call + " (flag " +
                             std::to_string(flag) + ")");
}
template <class P>
P* CheckPtr(P* ptr, const char* call) {
  if (ptr == nullptr) throw std::runtime_error(std::string("CVODE setup failed in ") + call);
  return ptr;
}

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'd by SUNDIALS
  std::string s = name != nullptr ? name : "CV_UNKNOWN";
  std::free(name);
  return s;
}

}  // namespace

void Validate(const IntegratorOptions& o) {
  using models::ParameterError;
  if (!(std::isfinite(o.rtol) && o.rtol > 0.0 && o.rtol < 1.0))
    throw ParameterError("rtol", "must be in (0, 1)");
  if (!(std::isfinite(o.atol) && o.atol > 0.0)) throw ParameterError("atol", "must be > 0");
  if (o.max_steps_per_call <= 0) throw ParameterError("max_steps", "must be > 0");
  if (!(std::isfinite(o.max_step) && o.max_step >= 0.0))
    throw ParameterError("max_step", "must be >= 0 (0 = no limit)");
}

struct Integrator::Cvode {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver ls = nullptr;

  ~Cvode() {
    if (mem != nullptr) CVodeFree(&mem);
    if (nls != nullptr) SUNNonlinSolFree(nls);
    if (ls != nullptr) SUNLinSolFree(ls);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  // CVRhsFn: x_dot = f(t, x) with tau from the current torque program. A C frame: torque
  // programs must not throw, but if one does the step fails (-1) instead of unwinding CVODE.
  static int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user) noexcept {
    try {
      auto* self = static_cast<Integrator*>(user);
      const double* x = N_VGetArrayPointer(y);
      double* xdot = N_VGetArrayPointer(ydot);
      if (self->system_ != nullptr) return self->system_->Rhs(t, x, xdot) ? 0 : 1;
      const double tau = self->torque_ != nullptr ? (*self->torque_)(t, x) : 0.0;
      if (!std::isfinite(tau)) return 1;  // recoverable: CVODE retries with a smaller step
      return self->model_->Derivatives(x, tau, xdot, nullptr) ? 0 : 1;
    } catch (...) {
      return -1;
    }
  }

  // CVRootFn: the registered root functions; an exception fails the step (-1).
  static int Roots(realtype t, N_Vector y, realtype* gout, void* user) noexcept {
    try {
      auto* self = static_cast<Integrator*>(user);
      self->roots_(t, N_VGetArrayPointer(y), gout);
      return 0;
    } catch (...) {
      return -1;
    }
  }

  // Keeps CVODE's message for the status instead of printing it.
  static void OnError(int /*code*/, const char* /*module*/, const char* function, char* msg,
                      void* user) noexcept {
    try {
      auto* self = static_cast<Integrator*>(user);
      self->last_error_ = std::string(function) + ": " + msg;
    } catch (...) {
    }
  }
};

Integrator::Integrator(const models::Model& model, const IntegratorOptions& options)
    : model_(&model), options_(options), n_(model.nx()), cvode_(std::make_unique<Cvode>()) {
  Setup();
}

Integrator::Integrator(const OdeSystem& system, const IntegratorOptions& options)
    : system_(&system), options_(options), n_(system.size()), cvode_(std::make_unique<Cvode>()) {
  if (n_ <= 0) throw models::ParameterError("size", "an ODE system needs at least one state");
  Setup();
}

void Integrator::Setup() {
  Validate(options_);
  Cvode& c = *cvode_;
  Check(SUNContext_Create(nullptr, &c.context), "SUNContext_Create");
  c.y = CheckPtr(N_VNew_Serial(n_, c.context), "N_VNew_Serial");
  N_VConst(0.0, c.y);
  const int lmm = options_.method == Method::kAdams ? CV_ADAMS : CV_BDF;
  c.mem = CheckPtr(CVodeCreate(lmm, c.context), "CVodeCreate");
  Check(CVodeSetErrHandlerFn(c.mem, &Cvode::OnError, this), "CVodeSetErrHandlerFn");
  Check(CVodeInit(c.mem, &Cvode::Rhs, 0.0, c.y), "CVodeInit");
  Check(CVodeSetUserData(c.mem, this), "CVodeSetUserData");
  Check(CVodeSStolerances(c.mem, options_.rtol, options_.atol), "CVodeSStolerances");
  Check(CVodeSetMaxNumSteps(c.mem, options_.max_steps_per_call), "CVodeSetMaxNumSteps");
  if (options_.max_step > 0.0) Check(CVodeSetMaxStep(c.mem, options_.max_step), "CVodeSetMaxStep");
  if (options_.method == Method::kAdams) {
    c.nls = CheckPtr(SUNNonlinSol_FixedPoint(c.y, 0, c.context), "SUNNonlinSol_FixedPoint");
    Check(CVodeSetNonlinearSolver(c.mem, c.nls), "CVodeSetNonlinearSolver");
  } else {
    c.matrix = CheckPtr(SUNDenseMatrix(n_, n_, c.context), "SUNDenseMatrix");
    c.ls = CheckPtr(SUNLinSol_Dense(c.y, c.matrix, c.context), "SUNLinSol_Dense");
    Check(CVodeSetLinearSolver(c.mem, c.ls, c.matrix), "CVodeSetLinearSolver");
  }
}

Integrator::~Integrator() = default;

void Integrator::Reset(double t, const double* x) {
  if (!std::isfinite(t)) throw models::ParameterError("t", "initial time must be finite");
  for (int i = 0; i < n_; ++i)
    if (!std::isfinite(x[i]))
      throw models::ParameterError(
          model_ != nullptr ? model_->StateNames()[i] : "x[" + std::to_string(i) + "]",
          "initial value must be finite");
  double* y = N_VGetArrayPointer(cvode_->y);
  for (int i = 0; i < n_; ++i) y[i] = x[i];
  t_ = t;
  Check(CVodeReInit(cvode_->mem, t_, cvode_->y), "CVodeReInit");
  restart_pending_ = false;
  restarts_ = 0;
}

const double* Integrator::state() const { return N_VGetArrayPointer(cvode_->y); }

const models::Model& Integrator::model() const {
  if (model_ == nullptr) throw std::logic_error("Integrator::model: integrating an OdeSystem");
  return *model_;
}

void Integrator::SetRoots(int count, RootFn g) {
  if (count < 0 || (count > 0 && !g))
    throw models::ParameterError("roots", "needs a count >= 0 and a function when count > 0");
  roots_ = std::move(g);
  roots_found_.assign(count, 0);
  Check(CVodeRootInit(cvode_->mem, count, count > 0 ? &Cvode::Roots : nullptr), "CVodeRootInit");
}

AdvanceResult Integrator::AdvanceTo(double t_out) {
  const auto no_torque = [](double, const double*) { return 0.0; };
  return AdvanceTo(t_out, no_torque);
}

AdvanceResult Integrator::AdvanceTo(double t_out, TorqueFn torque) {
  AdvanceResult result;
  if (!(t_out >= t_)) {
    result.status = Status::kFault;
    result.reason = "AdvanceTo: t_out is before the current time";
    return result;
  }
  if (t_out == t_) return result;
  Cvode& c = *cvode_;
  if (restart_pending_) {
    Check(CVodeReInit(c.mem, t_, c.y), "CVodeReInit");
    restart_pending_ = false;
    ++restarts_;
  }
  torque_ = &torque;
  last_error_.clear();
  CVodeSetStopTime(c.mem, t_out);
  realtype t_reached = t_;
  const int flag = CVode(c.mem, t_out, c.y, &t_reached, CV_NORMAL);
  torque_ = nullptr;
  t_ = t_reached;
  result.flag = flag;
  if (flag == CV_ROOT_RETURN) {
    result.root = true;
    Check(CVodeGetRootInfo(c.mem, roots_found_.data()), "CVodeGetRootInfo");
  }
  if (flag < 0) {
    result.status = Status::kFault;
    result.reason = FlagName(flag) + (last_error_.empty() ? "" : ": " + last_error_);
  }
  return result;
}

IntegratorStats Integrator::stats() const {
  IntegratorStats s;
  void* mem = cvode_->mem;
  long value = 0;
  if (CVodeGetNumSteps(mem, &value) == CV_SUCCESS) s.steps = value;
  if (CVodeGetNumRhsEvals(mem, &value) == CV_SUCCESS) s.rhs_evals = value;
  if (CVodeGetNumErrTestFails(mem, &value) == CV_SUCCESS) s.error_test_failures = value;
  if (CVodeGetNumNonlinSolvConvFails(mem, &value) == CV_SUCCESS) s.convergence_failures = value;
  realtype h = 0.0;
  if (CVodeGetLastStep(mem, &h) == CV_SUCCESS) s.last_step = h;
  int order = 0;
  if (CVodeGetLastOrder(mem, &order) == CV_SUCCESS) s.last_order = order;
  s.restarts = restarts_;
  return s;
}

}  // namespace sleigh::sim
