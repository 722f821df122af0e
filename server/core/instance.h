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
// FAULT with CVODE's reason; it is no longer stepped until Reset.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "config.h"
#include "sleigh/control/controller.h"
#include "sleigh/models/model.h"
#include "sleigh/sim/integrator.h"
#include "types.h"

namespace sleigh::server {

// The mode a goal puts an instance in (NoGoal: none).
ControlMode ModeOf(const control::Goal& goal);

class Instance {
 public:
  // Builds the instance at simulated time t0. Throws CommandError: UNKNOWN_MODEL,
  // INVALID_PARAMETER, INVALID_STATE, INVALID_GOAL, NOT_ACTUATED, TORQUE_LIMIT.
  Instance(std::string id, const InstanceSpec& spec, const InstanceDefaults& defaults, double t0,
           double wall_now);
  ~Instance();

  const std::string& id() const { return id_; }
  const models::Model& model() const { return *model_; }
  ControlMode mode() const { return mode_; }
  InstanceStatus status() const { return status_; }
  const std::string& fault_reason() const { return fault_reason_; }
  bool has_controller() const { return controller_ != nullptr; }
  double time() const { return integrator_->time(); }
  const double* state() const { return integrator_->state(); }
  double held_torque() const { return held_torque_; }
  double torque_limit() const { return torque_limit_; }  // [N m]

  // Commands; each throws CommandError and changes nothing when rejected.
  // Torque: returns true when this command cancelled a server-side goal.
  bool CommandTorque(double tau, TorqueSource source, double wall_now);
  void SetGoal(const control::Goal& goal, double t);
  // Back to the model's initial state overridden by `init`, at time t; keeps the goal (its
  // controller restarts), zeroes a held external torque, clears FAULT.
  void Reset(const models::ParamMap& init, double t);
  // Merges `params` into the current ones and continues from the current state. Only the
  // physical names: a model's scaled set (passive_rotor's eps, K, m) is taken at spawn only.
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
  InstanceSnapshot Snapshot() const;

 private:
  double TorqueAt(double t, const double* x) const;
  void NewController();  // re-arms the saturation report
  // The controller for `goal` on `model`; nullptr for NoGoal. Throws CommandError.
  std::unique_ptr<control::Controller> MakeControllerFor(const models::Model& model,
                                                         const control::Goal& goal, double t) const;

  std::string id_;
  std::string model_id_;
  models::ParamMap params_;
  sim::IntegratorOptions integrator_options_;
  // Declared in dependency order: the integrator and the controller refer to the model.
  std::unique_ptr<models::Model> model_;
  std::unique_ptr<sim::Integrator> integrator_;
  std::unique_ptr<control::Controller> controller_;
  control::Goal goal_;
  ControlMode mode_ = ControlMode::kNone;
  InstanceStatus status_ = InstanceStatus::kRunning;
  std::string fault_reason_;
  double torque_limit_ = 0.0;     // [N m] external commands above it are rejected, controllers saturated
  double command_timeout_ = 0.0;  // [s] wall, 0 = off
  double held_torque_ = 0.0;      // [N m] external mode
  TorqueSource torque_source_ = TorqueSource::kRequest;
  double last_command_wall_ = 0.0;  // [s]
  bool expired_ = false;            // the watchdog already fired for the last command
  bool writer_lost_ = false;        // the fail-safe already fired for the last topic command
  double spawned_at_ = 0.0;
  std::vector<double> xdot_;        // scratch for lambda
  // Set inside the right-hand side when the controller's torque was clipped (a flag, no
  // allocation); reported once per controller.
  mutable bool saturated_ = false;
  bool saturation_reported_ = false;
};

}  // namespace sleigh::server
