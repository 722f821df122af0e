// Controllers map (t, state, explicit controller state) to the one torque of a sleigh.
//
// Contract (the server and the offline tools rely on it):
//  * Torque(t, x) is evaluated inside the integrator's right-hand side: it is const, pure in
//    (t, x) and the controller's state, does not allocate and does not throw.
//  * Update(t, x) is called by the owner of time between integration intervals (every server
//    tick, every output sample offline). It may change the controller's state (period averages,
//    integral terms, pursuit goal point, switching). It returns true when the torque law changed
//    discontinuously, so the owner restarts the integrator's history (MarkDiscontinuity).
//  * Status() says what the controller computed and how tracking goes.
//  * Restart(t) is the controller for the same goal on the same model as if the run began
//    again at t (the server's reset: back to an initial state, the goal kept). What is cheap to
//    plan is made again at t exactly as MakeController(model, goal, t) makes it: open loop, well
//    switching, harmonic balance (speed/heading, path; under a millisecond, solved cold as at
//    spawn, not warm from the outer loop's last plan). The shooting speed plan (0.2-0.9 s) is not
//    solved again: the restart is the controller as it was right after planning, its forcing
//    phase still counting from the t0 the goal was set at. Called between integration
//    intervals, never in the right-hand side; it may allocate. Throws ParameterError only where
//    MakeController would (a harmonic-balance solve that fails; the same inputs solve the same
//    way, so not in practice).
// Why Restart(t) and not Clone() plus a reset of the copy: a copy carries what Update changed
// since (the outer loops' amplitude and commanded speed, the period meter, the switch), and each
// controller would need a second, hand-kept list of what to put back. Each controller already
// holds what it was made from (goal, t0, the model's parameters, the solved plan), so it builds
// itself again from that, and a member added later starts as the constructor starts it.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sleigh/control/goal.h"
#include "sleigh/models/model.h"

namespace sleigh::control {

struct ControllerStatus {
  std::string kind;        // GoalKind
  std::string method;      // "open_loop", "harmonic_balance", "shooting", "pd_then_periodic", ...
  bool solved = false;     // the plan (harmonic balance, shooting) converged
  bool converged = false;  // tracking errors are within the controller's tolerance
  bool finished = false;   // end of a waypoint path reached
  std::string message;     // why not solved / what happened last
  // The input the plan uses: tau = tau0 + A sin|cos(Omega t) + feedback.
  double A = 0.0, Omega = 0.0, tau0 = 0.0;
  // Predicted limit cycle and other solution values, by name (e.g. u_c, A_u, ...).
  std::vector<std::pair<std::string, double>> plan;
  // Tracking, refreshed once per forcing period (NaN until measured):
  double measured_speed = kUnset;  // [m/s] period-averaged planar speed
  double mean_heading = kUnset;    // [rad] heading averaged over the last period (unwrapped)
  double speed_error = kUnset;     // e_v = (v_bar - v_d) / v_d
  double heading_error = kUnset;   // [rad] mean heading minus reference, wrapped
  double cross_track = kUnset;     // [m] signed distance of the period-mean position to the path

  // Calls f(name, member) for every field above, in order: printers, translators' tests and
  // any other code that needs the field list use this instead of spelling it out again.
  template <class Self, class F>
  static void VisitFields(Self& s, F&& f) {
    f("kind", s.kind);
    f("method", s.method);
    f("solved", s.solved);
    f("converged", s.converged);
    f("finished", s.finished);
    f("message", s.message);
    f("A", s.A);
    f("Omega", s.Omega);
    f("tau0", s.tau0);
    f("plan", s.plan);
    f("measured_speed", s.measured_speed);
    f("mean_heading", s.mean_heading);
    f("speed_error", s.speed_error);
    f("heading_error", s.heading_error);
    f("cross_track", s.cross_track);
  }
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual double Torque(double t, const double* x) const = 0;
  virtual bool Update(double t, const double* x) = 0;
  virtual ControllerStatus Status() const = 0;
  virtual std::unique_ptr<Controller> Restart(double t) const = 0;
};

// The text's own variants, for reproducing its figures as printed (sleigh-analyze track --plan,
// --outer-loop); the defaults are ours. They apply to the harmonic-balance controllers of the
// viscous sleigh (speed and path goals); other goals ignore them.
struct ControllerOptions {
  bool dissertation_plan = false;  // path goals: the phase convention of (4.7) (PlanKind)
  bool outer_loop = true;          // speed and path goals: the per-period speed/radius correction
};

// Builds the controller for a goal on a model. Throws models::ParameterError naming the bad
// goal field (negative speed, empty or non-finite path, radius <= 0, a goal the model cannot
// follow, a plan that does not converge). `t0` is the time the goal starts.
std::unique_ptr<Controller> MakeController(const models::Model& model, const Goal& goal,
                                           double t0 = 0.0, const ControllerOptions& options = {});

// Validates the goal's own fields, independent of a model (also throws ParameterError).
void Validate(const Goal& goal);

}  // namespace sleigh::control
