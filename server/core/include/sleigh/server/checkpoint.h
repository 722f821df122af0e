// Crash recovery: a fleet checkpoint is everything sleighd needs to carry its fleet over a
// kill -9, as plain data (no JSON, files or clocks here: the JSON form is
// server/json/checkpoint_json.h, the files and the writer thread server/state/).
//
// What is kept, per instance (InstanceRecord): id, model, the physical parameter set, the
// tolerances and limits, the spawn's initial state and time (what reset goes back to), the
// current state x at time t, the control mode with the held external torque, the goal with the
// inputs of its plan (the simulated time t0 its forcing phase counts from, and the time of the
// last reset that restarted the controller), and FAULT with its reason. Per world: the tick,
// the simulated time and the pace (rate, real-time factor, time mode, paused).
//
// A controller is kept as the inputs of its plan, not as its solved numbers: MakePlan is a pure
// function of (model, parameters, goal, t0, torque limit), so planning the same inputs again
// gives the same plan (the same harmonic-balance or shooting solve, the same forcing phase), and
// Controller::Restart(reset time) gives what a reset made of it. What the controller's feedback
// loops learned since (the outer loop's amplitude correction, the period meter's windows, a
// well switch already made) is not kept: after a restore they start again from the plan, as
// after a reset, while the state goes on from x. A torque held from a sleigh/torque topic writer
// comes back as zero torque (external mode): that writer's liveliness cannot be known across the
// restart, and a live writer writes again within its lease; a torque held from a request comes
// back as it was. Lockstep controller registrations, plans in flight (not acknowledged yet) and
// the event history are not kept.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sleigh/control/goal.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"
#include "sleigh/server/commands.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::server {

struct InstanceRecord {
  std::string id;
  std::string model;             // catalogue id
  models::ParamMap params;       // the physical set (a scaled spawn is kept as what it made)
  double torque_limit = 0.0;     // [N m]
  double command_timeout = 0.0;  // [s] wall, 0 = off
  sim::IntegratorOptions integrator;
  double spawned_at = 0.0;  // [s] simulated
  std::vector<double> x0;   // the spawn's initial state (reset's default), size nx
  double t = 0.0;           // [s] simulated time of x
  std::vector<double> x;    // [q; v], size nx
  protocol::ControlMode mode = protocol::ControlMode::kNone;
  double held_torque = 0.0;  // [N m] external mode
  TorqueSource torque_source = TorqueSource::kRequest;
  control::Goal goal;                  // NoGoal: no controller
  double plan_t0 = 0.0;                // [s] simulated: the PlanRequest::t0 of the goal's plan
  std::optional<double> restarted_at;  // [s] simulated: the last reset since the plan
  protocol::InstanceStatus status = protocol::InstanceStatus::kRunning;
  std::string fault_reason;
};

struct FleetCheckpoint {
  // The JSON form's "format" (checkpoint_json.h); a reader refuses a newer one.
  static constexpr int kFormatVersion = 1;
  std::string server;  // the name of the server that wrote it
  uint64_t tick = 0;
  double sim_time = 0.0;   // [s]
  double rate_hz = 100.0;  // the pace, as the scheduler had it
  double rtf = 1.0;
  protocol::TimeMode time_mode = protocol::TimeMode::kRealtime;  // never kKeep
  bool paused = false;
  std::vector<InstanceRecord> instances;  // in fleet (spawn) order
};

// A checkpoint that cannot be read or restored: what() is one line naming the file and field.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sleigh::server
