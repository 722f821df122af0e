// One simulated sleigh: a model, its CVODE integrator, an optional server-side controller, the
// control mode, the held external torque, limits, the command watchdog and the status.
//
// Control modes:
//   none      tau = 0
//   external  tau = the last accepted torque command, held constant (zero-order hold) from the
//             tick after it arrived; the integrator restarts its history when it changes
//   periodic, speed_heading, path, well
//             tau = Controller::Torque(t, x) inside the right-hand side, saturated at
//             +-torque_limit (the applied, saturated value is what State.tau shows);
//             Controller::Update at every tick boundary (before the interval it governs)
// A torque command switches to external and drops the controller (the caller reports it).
//
// Fail-safes (zero torque, mode stays external until the next command):
//   * command timeout: in external mode, no torque command for `command_timeout` seconds of
//     wall time while the world runs (0 = off; paused time does not count);
//   * torque writer lost: the sleigh/torque writer that fed this instance went away.
// Rejected commands (CommandError) change nothing. An integration failure puts the instance in
// FAULT with CVODE's reason; it is no longer stepped until Reset. In FAULT it refuses torque
// and parameter changes (FAULTED) but takes a goal (none or a new one), which its reset starts.
// Work budget: one Advance takes at most max_steps CVODE steps (default
// models::kDefaultMaxSteps); an instance that needs more faults with CV_TOO_MUCH_WORK, so that
// its integration never costs the other instances their ticks.
//
// Controllers are planned by MakePlan (planner.h), which may run on another thread: a goal or a
// parameter change with a goal is split into RequestFor/PrepareParams (on the simulation thread,
// cheap), MakePlan (anywhere) and ApplyGoal/ApplyParams (on the simulation thread). SetGoal and
// SetParams do all three in place (startup, config checks, tests).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/models/model.h"
#include "sleigh/server/checkpoint.h"
#include "sleigh/server/commands.h"
#include "sleigh/server/config.h"
#include "sleigh/server/planner.h"
#include "sleigh/server/types.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::server {

class Instance {
 public:
  // Builds the instance at simulated time t0 in mode none: `spec.goal` is not looked at (the
  // caller plans it and calls ApplyGoal, or SetGoal). Throws CommandError: UNKNOWN_MODEL,
  // INVALID_PARAMETER, INVALID_STATE.
  Instance(std::string id, const InstanceSpec& spec, const InstanceDefaults& defaults, double t0,
           double wall_now);
  ~Instance();

  const std::string& id() const { return id_; }
  const models::Model& model() const { return *model_; }
  ControlMode mode() const { return mode_; }
  InstanceStatus status() const { return status_; }
  const std::string& fault_reason() const { return fault_reason_; }
  bool has_controller() const { return controller_ != nullptr; }
  const control::Goal& goal() const { return goal_; }
  double time() const { return integrator_->time(); }
  const double* state() const { return integrator_->state(); }
  double held_torque() const { return held_torque_; }
  double torque_limit() const { return torque_limit_; }  // [N m]
  // [s] UTC when it joined the fleet (the catalogue's spawned_utc), 0 when unknown.
  double spawned_utc() const { return spawned_utc_; }
  void SetSpawnedUtc(double utc) { spawned_utc_ = utc; }

  // A spawn whose goal was planned elsewhere starts at t (its initial state, spawned_at = t).
  void StartAt(double t, double wall_now);

  // Commands; each throws CommandError and changes nothing when rejected.
  // Torque: returns true when this command cancelled a server-side goal.
  bool CommandTorque(double tau, TorqueSource source, double wall_now);

  // What planning `goal` (not NoGoal) for this instance takes, at simulated time t; with
  // `model` (from PrepareParams): for those parameters.
  PlanRequest RequestFor(const control::Goal& goal, double t) const;
  PlanRequest RequestFor(const control::Goal& goal, double t, const models::Model& model) const;
  // Switches to `goal` with its finished plan (NoGoal: an empty plan): mode, controller, zero
  // held torque. Also in FAULT: the instance stays there, and its reset starts the new goal (a
  // goal that faulted it would otherwise fault it again after every reset; `goal none` and a
  // new goal are the way out short of a kill).
  void ApplyGoal(const control::Goal& goal, Plan plan);
  // RequestFor + MakePlan + ApplyGoal here.
  void SetGoal(const control::Goal& goal, double t);

  // Back to the model's initial state overridden by `init`, at time t; keeps the goal, zeroes a
  // held external torque, clears FAULT. The controller restarts without a new solve where a
  // solve is expensive: a shooting plan is reused (a copy of the controller as it was planned,
  // whose forcing phase counts from when the goal was set); the other controllers (harmonic
  // balance, under a millisecond; open loop; well switching) are re-made at t.
  void Reset(const models::ParamMap& init, double t);

  // Validates `params` merged into the current ones and returns the model they make (nothing
  // changes yet). Only the physical names: a model's scaled set (passive_rotor's eps, K, m) is
  // taken at spawn only. Throws INVALID_PARAMETER, FAULTED.
  std::unique_ptr<models::Model> PrepareParams(const models::ParamMap& params) const;
  // Switches to `model` and, when the instance has a goal, to `plan` (the same goal planned for
  // `model`); continues from the current state at time t.
  void ApplyParams(std::unique_ptr<models::Model> model, Plan plan, double t);
  // PrepareParams + (MakePlan) + ApplyParams here.
  void SetParams(const models::ParamMap& params, double t);

  // True once per controller (goal set, reset, parameters changed): the first time after a tick
  // in which the controller asked for more than +-torque_limit and got the limit instead.
  bool TakeSaturation();

  // Fail-safes at tick boundaries; each returns true when it zeroed the torque just now.
  bool ExpireCommand(double wall_now);
  bool LoseTorqueWriter();
  // The world moves again after a pause (resume or step): the watchdog counts from now.
  void RestartWatchdog(double wall_now) { last_command_wall_ = wall_now; }

  // Integrates to t_to (Controller::Update first). False when the integration failed just now:
  // the instance is in FAULT and fault_reason() says why. Never throws.
  bool Advance(double t_to);

  // The current state for publishing (uses preallocated scratch).
  StateView View(uint64_t tick);
  control::ControllerStatus ControllerStatus() const;
  // The catalogue entry; `server` is left empty (the world fills it in).
  protocol::InstanceInfo Snapshot() const;

  // Crash recovery (checkpoint.h; instance_record.cc). Record: everything Restore needs, as
  // plain data. Restore: the instance as recorded, its goal planned again in place from the
  // record's plan inputs; the watchdog counts from wall_now. Throws CommandError as the
  // constructor and MakePlan do, INVALID_STATE for a state of the wrong size or not finite.
  InstanceRecord Record() const;
  static std::unique_ptr<Instance> Restore(const InstanceRecord& record, double wall_now);

 private:
  double TorqueAt(double t, const double* x) const;
  void RequireNotFaulted() const;
  // Takes over a plan's controller (and the model it was built on).
  void InstallController(Plan plan);

  std::string id_;
  std::string model_id_;
  models::ParamMap params_;
  sim::IntegratorOptions integrator_options_;
  // Declared in dependency order: the integrator and the controllers refer to the models.
  std::unique_ptr<models::Model> model_;
  std::unique_ptr<models::Model> controller_model_;  // the model the controller was planned on
  std::unique_ptr<sim::Integrator> integrator_;
  std::unique_ptr<control::Controller> controller_;
  control::Goal goal_;
  ControlMode mode_ = ControlMode::kNone;
  InstanceStatus status_ = InstanceStatus::kRunning;
  std::string fault_reason_;
  double torque_limit_ =
      0.0;  // [N m] external commands above it are rejected, controllers saturated
  double command_timeout_ = 0.0;  // [s] wall, 0 = off
  double held_torque_ = 0.0;      // [N m] external mode
  TorqueSource torque_source_ = TorqueSource::kRequest;
  double last_command_wall_ = 0.0;  // [s]
  bool expired_ = false;            // the watchdog already fired for the last command
  bool writer_lost_ = false;        // the fail-safe already fired for the last topic command
  double spawned_at_ = 0.0;
  double plan_t0_ = 0.0;                // [s] the t0 of the controller's plan
  std::optional<double> restarted_at_;  // [s] the last Reset that restarted the controller
  double spawned_utc_ = 0.0;            // [s]
  std::vector<double> x0_;              // the initial state of the spawn
  std::vector<double> xdot_;            // scratch for lambda
  // Set inside the right-hand side when the controller's torque was clipped (a flag, no
  // allocation); reported once per controller.
  mutable bool saturated_ = false;
  bool saturation_reported_ = false;
};

}  // namespace sleigh::server
