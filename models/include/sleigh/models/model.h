// The runtime face of a model: what the integrator, the controllers, the CLI and the server see.
//
// State layout (every model): x = [q; v] with
//   q (nq): generalized coordinates, pose first (x, y, theta), then the shape r;
//   v (nv): reduced velocities, the dissertation's xi (2.6); nv = nq - 1 (one Pfaffian constraint).
// Dynamics: x_dot = [S(q) v; v_dot(q, v, tau)], with S the kinematic map of (2.7) and v_dot the
// reduced equations (2.9). lambda is the constraint multiplier of (2.5) for the constraint row
// W(q) the model documents (force = W^T lambda).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sleigh/models/params.h"

namespace sleigh::models {

// One named entry of the state vector.
struct Coordinate {
  std::string name;         // e.g. "theta", "u", "omega1"
  std::string unit;         // "m", "rad", "m/s", "rad/s"
  bool periodic = false;    // an angle that may be wrapped to (-pi, pi] in outputs
  std::string description;  // one line
};

// How the server-side controllers (control/controller.h, MakeController) serve the goals on an
// actuated model: per-model facts, kept in the catalogue entry rather than in tests of the id.
enum class SpeedPlan {
  // A periodic orbit by shooting and an amplitude search (control/shooting.h): any periodically
  // driven model; speed only, no heading law.
  kShooting,
  // Chapter 3-4's harmonic balance (control/harmonic_balance.h) on the viscous sleigh's reduced
  // equations (3.1)-(3.2): speed with or without a heading ((4.4), (3.11)). The model's
  // parameters must be the viscous sleigh's (m, I, b, c): the plan is solved on them.
  kHarmonicBalance,
};

// The PD law of a well goal, tau = -K_p (s - s_d) - K_d s_dot (8.2.4).
struct PdGains {
  double Kp = 0.0;  // [N m/rad]
  double Kd = 0.0;  // [N m s/rad]
};

struct ControlFacts {
  SpeedPlan speed = SpeedPlan::kShooting;  // what plans a speed goal
  // Path goals: vector pursuit (4.1.1) on Chapter 4's harmonic balance; only with
  // speed = kHarmonicBalance.
  bool path_goals = false;
  // Bistable models (ShapeWells): the gains a well goal takes when it gives none. The model's
  // Info() says where they come from. Unset on every other model.
  std::optional<PdGains> well_gains;
};

struct ModelInfo {
  std::string id;         // catalogue id, e.g. "viscous"
  std::string summary;    // one line: what the model is
  std::string reference;  // where in the dissertation, e.g. "(3.1)-(3.2)"
  std::vector<ParamSpec> params;
  std::vector<Coordinate> q;  // generalized coordinates; q[0..2] = x, y, theta
  std::vector<Coordinate> v;  // reduced velocities
  std::string input;          // what the torque tau drives; empty if the model has no actuator
  bool has_closed_form = false;
  // Optional alternative parameter set (e.g. the dissertation's scaled eps, K form). A user gives
  // either `params` or these (plus any of `params` the note says are shared); mixing the two sets
  // is a ParameterError. Empty for most models.
  std::vector<ParamSpec> scaled_params;
  std::string scaled_note;  // one line: how the scaled set maps to `params`
  ControlFacts control;     // which controllers serve its goals (actuated models)
};

// Which implementation evaluates the reduced equations.
enum class EvalPath {
  kClosedForm,  // the dissertation's printed (or re-derived) reduced equations; fast
  kEngine,      // the generic nonholonomic engine on M, V, W, R, S with AutoDiff
};
const char* ToString(EvalPath path);

class Model {
 public:
  virtual ~Model() = default;

  virtual const ModelInfo& info() const = 0;
  virtual EvalPath path() const = 0;
  // Current parameter values by name (after validation).
  virtual ParamMap Params() const = 0;

  int nq() const { return static_cast<int>(info().q.size()); }
  int nv() const { return static_cast<int>(info().v.size()); }
  int nx() const { return nq() + nv(); }
  bool actuated() const { return !info().input.empty(); }

  // x_dot = f(x, tau) and the constraint multiplier. Pure; no allocation.
  // Returns false when any output is not finite (a recoverable error for the integrator).
  virtual bool Derivatives(const double* x, double tau, double* xdot, double* lambda) const = 0;

  // Kinetic energy 1/2 q_dot^T M(q) q_dot with q_dot = S(q) v, and potential V(q).
  virtual double KineticEnergy(const double* x) const = 0;
  virtual double PotentialEnergy(const double* x) const = 0;
  double Energy(const double* x) const { return KineticEnergy(x) + PotentialEnergy(x); }

  // W(q) q_dot for the q_dot this model produces; zero up to round-off by construction.
  virtual double ConstraintVelocity(const double* x) const = 0;

  // Mechanical power of the input: tau * B(q)^T q_dot.
  virtual double InputPower(const double* x, double tau) const = 0;

  // Jacobian of x_dot = f(x, tau): dfdx (nx x nx, column-major, dfdx[i + nx j] = d xdot_i /
  // d x_j) and, when dfdtau is not null, d xdot / d tau (nx). Forward AutoDiff through the
  // generic engine (engine.h, Jacobian), or through the closed form where the model templates it
  // (closed_form_jacobian.h: passive_rotor) and path() is kClosedForm; the closed forms are held
  // equal to the engine in the tests. Returns false when a value is not finite. Allocates
  // nothing.
  virtual bool StateJacobian(const double* x, double tau, double* dfdx, double* dfdtau) const = 0;
  // Total energy (kinetic + potential) and its gradient with respect to x (nx), by AutoDiff.
  virtual double EnergyGradient(const double* x, double* gradient) const = 0;

  // The dissertation's figure initial condition for this model (size nx).
  virtual std::vector<double> DefaultInitialState() const = 0;

  // Index of a named coordinate in x = [q; v], or -1.
  int IndexOf(const std::string& name) const;
  // All names of x in order.
  std::vector<std::string> StateNames() const;
};

// Creates a model of the catalogue; throws ParameterError for unknown ids, unknown or invalid
// parameters. `path` kClosedForm falls back to the engine for models without a closed form
// when `allow_fallback` is set.
std::unique_ptr<Model> MakeModel(const std::string& id, const ParamMap& params = {},
                                 EvalPath path = EvalPath::kClosedForm, bool allow_fallback = true);

// The whole catalogue, in a fixed order.
const std::vector<ModelInfo>& Catalogue();

// Bistable models (compliant, kresling): the shape coordinate, its rate, and the shape values of
// the two potential minima (lower < upper). Empty for every other model.
struct Wells {
  int shape_index = -1;  // index of the shape angle in x = [q; v]
  int rate_index = -1;   // index of its rate in x
  double lower = 0.0;    // well 0
  double upper = 0.0;    // well 1
};
std::optional<Wells> ShapeWells(const Model& model);

// Fills x0 (size nx) from the model's default state, overridden by named entries.
// Unknown names throw ParameterError; non-finite values too.
std::vector<double> InitialState(const Model& model, const ParamMap& overrides);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace sleigh::models
