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
// Root finding (CVodeRootInit): SetRoots registers functions g_i(t, x); AdvanceTo then stops
// early where one changes sign, at the root's time (CVODE's tolerance: about 100 unit round-offs
// of t) with the state interpolated there, and roots_found() says which g_i crossed and which
// way. The next AdvanceTo carries on from the root. Poincare sections are built on this.
//
// Besides a catalogue model, an OdeSystem (any x_dot = f(t, x)) can be integrated: the
// variational equations of an analysis, or a test system with a known answer.
//
// Failures never abort the process: a non-finite derivative is reported to CVODE as a
// recoverable error (it retries with a smaller step); when CVODE gives up, AdvanceTo returns
// kFault with CVODE's flag name and message and the state stays at the last good point.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sleigh/models/model.h"
#include "sleigh/sim/function_ref.h"

namespace sleigh::sim {

enum class Method { kAdams, kBdf };

struct IntegratorOptions {
  double rtol = 1e-8;   // relative tolerance
  double atol = 1e-10;  // absolute tolerance (every component)
  Method method = Method::kAdams;
  long max_steps_per_call = 100000;  // CVODE mxstep for one AdvanceTo
  double max_step = 0.0;             // [s] largest internal step; 0 = no limit
};
// Throws models::ParameterError naming the bad field.
void Validate(const IntegratorOptions& options);

struct IntegratorStats {
  long steps = 0;      // internal steps since the last Reset
  long rhs_evals = 0;  // right-hand side evaluations
  long error_test_failures = 0;
  long convergence_failures = 0;
  long restarts = 0;       // MarkDiscontinuity restarts
  double last_step = 0.0;  // [s]
  int last_order = 0;
};

enum class Status { kOk, kFault };

struct AdvanceResult {
  Status status = Status::kOk;
  int flag = 0;        // CVODE return flag
  std::string reason;  // empty on success; CVODE's flag name and message on failure
  bool root = false;   // stopped before t_out at a root of SetRoots' functions
  bool ok() const { return status == Status::kOk; }
};

// tau(t, x): must not throw and must be a pure function of (t, x) during one AdvanceTo.
using TorqueFn = FunctionRef<double(double, const double*)>;

// A first-order system x_dot = f(t, x) of fixed size, integrated instead of a model's state.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  // x_dot = f(t, x). Must not throw; false when x_dot is not finite (CVODE retries smaller).
  virtual bool Rhs(double t, const double* x, double* x_dot) const = 0;
};

// g(t, x, g_out): writes the count values g_i whose sign changes are roots. Must not throw and
// must be a pure function of (t, x) during one AdvanceTo; it may change between calls (CVODE
// re-evaluates it where it stopped), e.g. to move a level after a root.
using RootFn = std::function<void(double t, const double* x, double* g)>;

class Integrator {
 public:
  explicit Integrator(const models::Model& model, const IntegratorOptions& options = {});
  explicit Integrator(const OdeSystem& system, const IntegratorOptions& options = {});
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Sets time and state (size model.nx(), finite, else ParameterError) and restarts the method.
  void Reset(double t, const double* x);
  void Reset(double t, const std::vector<double>& x) { Reset(t, x.data()); }

  // Integrates to exactly t_out >= time() with the torque program. See the header comment.
  AdvanceResult AdvanceTo(double t_out, TorqueFn torque);
  // An OdeSystem, or a model with tau = 0.
  AdvanceResult AdvanceTo(double t_out);

  // Root functions for the following AdvanceTo calls (count 0 removes them). See the header.
  void SetRoots(int count, RootFn g);
  // After a result with root set: per g_i, +1 (rising), -1 (falling) or 0 (no crossing).
  const std::vector<int>& roots_found() const { return roots_found_; }

  // The next AdvanceTo restarts from the current state (order 1, fresh step size).
  void MarkDiscontinuity() { restart_pending_ = true; }

  double time() const { return t_; }
  const double* state() const;
  int size() const { return n_; }
  // The model integrated; only for an integrator made from a model (logic_error otherwise).
  const models::Model& model() const;
  const IntegratorOptions& options() const { return options_; }
  IntegratorStats stats() const;

 private:
  struct Cvode;  // owns the SUNDIALS objects, the right-hand side and the error handler
  void Setup();  // creates the SUNDIALS objects for n_ states and the options

  const models::Model* model_ = nullptr;  // exactly one of model_ and system_ is set
  const OdeSystem* system_ = nullptr;
  IntegratorOptions options_;
  int n_;
  RootFn roots_;
  std::vector<int> roots_found_;
  double t_ = 0.0;
  bool restart_pending_ = false;
  long restarts_ = 0;
  const TorqueFn* torque_ = nullptr;  // valid only inside AdvanceTo
  std::string last_error_;
  std::unique_ptr<Cvode> cvode_;
};

}  // namespace sleigh::sim
