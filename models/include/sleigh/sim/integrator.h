// CVODE adapter: advances one model instance in time. The only place that touches N_Vector.
//
// RAII over SUNContext, N_Vector, cvode_mem and the (non)linear solvers; every setup call is
// checked through one helper. Adams-Moulton with a fixed-point iteration for the smooth,
// nonstiff sleighs; BDF with a dense Newton solver when asked for.
//
// Time discipline: AdvanceTo(t_out) uses t_out as a stop time, so the solver never steps past it
// and a torque program may change discontinuously at t_out (zero-order hold of external torque,
// controller updates at tick boundaries). Call MarkDiscontinuity() after such a change so the
// next step restarts the multistep history instead of differencing across the jump.
//
// Failures never abort the process: a non-finite derivative is reported to CVODE as a
// recoverable error (it retries with a smaller step); when CVODE gives up, AdvanceTo returns
// kFault with CVODE's flag name and message and the state stays at the last good point.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sleigh/models/model.h"
#include "sleigh/sim/function_ref.h"

namespace sleigh::sim {

enum class Method { kAdams, kBdf };

struct IntegratorOptions {
  double rtol = 1e-8;               // relative tolerance
  double atol = 1e-10;              // absolute tolerance (every component)
  Method method = Method::kAdams;
  long max_steps_per_call = 100000; // CVODE mxstep for one AdvanceTo
  double max_step = 0.0;            // [s] largest internal step; 0 = no limit
};
// Throws models::ParameterError naming the bad field.
void Validate(const IntegratorOptions& options);

struct IntegratorStats {
  long steps = 0;                 // internal steps since the last Reset
  long rhs_evals = 0;             // right-hand side evaluations
  long error_test_failures = 0;
  long convergence_failures = 0;
  long restarts = 0;              // MarkDiscontinuity restarts
  double last_step = 0.0;         // [s]
  int last_order = 0;
};

enum class Status { kOk, kFault };

struct AdvanceResult {
  Status status = Status::kOk;
  int flag = 0;        // CVODE return flag
  std::string reason;  // empty on success; CVODE's flag name and message on failure
  bool ok() const { return status == Status::kOk; }
};

// tau(t, x): must not throw and must be a pure function of (t, x) during one AdvanceTo.
using TorqueFn = FunctionRef<double(double, const double*)>;

class Integrator {
 public:
  explicit Integrator(const models::Model& model, const IntegratorOptions& options = {});
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Sets time and state (size model.nx(), finite, else ParameterError) and restarts the method.
  void Reset(double t, const double* x);
  void Reset(double t, const std::vector<double>& x) { Reset(t, x.data()); }

  // Integrates to exactly t_out >= time() with the torque program. See the header comment.
  AdvanceResult AdvanceTo(double t_out, TorqueFn torque);

  // The next AdvanceTo restarts from the current state (order 1, fresh step size).
  void MarkDiscontinuity() { restart_pending_ = true; }

  double time() const { return t_; }
  const double* state() const;
  int size() const { return n_; }
  const models::Model& model() const { return model_; }
  const IntegratorOptions& options() const { return options_; }
  IntegratorStats stats() const;

 private:
  struct Cvode;  // owns the SUNDIALS objects, the right-hand side and the error handler

  const models::Model& model_;
  IntegratorOptions options_;
  int n_;
  double t_ = 0.0;
  bool restart_pending_ = false;
  long restarts_ = 0;
  const TorqueFn* torque_ = nullptr;  // valid only inside AdvanceTo
  std::string last_error_;
  std::unique_ptr<Cvode> cvode_;
};

}  // namespace sleigh::sim
