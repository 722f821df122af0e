// What the client library hands to its users: plain C++ values, no DDS types.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"

namespace sleigh::client {

using protocol::ControlMode;
using protocol::ErrorCode;
using protocol::EventKind;
using protocol::InstanceStatus;
using protocol::Severity;
using protocol::TimeMode;

// A request the server rejected (code = its typed error), or no answer in time (kTimeout).
// what() is one line: "INVALID_TORQUE: tau: must be finite, got nan".
class RequestError : public std::runtime_error {
 public:
  RequestError(ErrorCode code, const std::string& message)
      : std::runtime_error(std::string(protocol::ToString(code)) + ": " + message), code_(code), message_(message) {}
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }  // without the code

 private:
  ErrorCode code_;
  std::string message_;
};

// One entry of the fleet catalogue (sleigh/instances).
struct InstanceInfo {
  std::string id;
  std::string model;
  std::string server;
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;
  std::string status_reason;  // CVODE's reason in FAULT
  models::ParamMap params;
  std::vector<std::string> shape_names;
  std::vector<std::string> velocity_names;
  bool actuated = false;
  double torque_limit = 0.0;     // [N m]
  double command_timeout = 0.0;  // [s], 0 = off
  double spawned_at = 0.0;       // [s] simulated

  // x, y, theta, the shape names, the velocity names: the order of State::x, and the names
  // of `sleigh-analyze models`.
  std::vector<std::string> StateNames() const;
};

// One instance's state after a server tick.
struct State {
  std::string id;
  uint64_t seq = 0;          // server tick
  double t = 0.0;            // [s] simulated
  std::vector<double> x;     // [x, y, theta, shape..., velocities...] = the model's x = [q; v]
  size_t nq = 3;             // coordinates in x (pose + shape)
  double tau = 0.0;          // [N m]
  double lambda = 0.0;       // [N]
  double energy = 0.0;       // [J]
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;
};

struct Event {
  std::string server;
  uint64_t seq = 0;
  double sim_time = 0.0;   // [s]
  double wall_time = 0.0;  // [s] since the server started
  Severity severity = Severity::kInfo;
  EventKind kind = EventKind::kWorldChanged;
  ErrorCode code = ErrorCode::kOk;
  std::string id;          // empty for world events
  std::string text;
};

struct Clock {
  std::string server;
  uint64_t tick = 0;
  double sim_time = 0.0;   // [s]
  double wall_time = 0.0;  // [s]
  double rate_hz = 0.0;
  double rtf = 0.0;
  bool paused = false;
  bool as_fast_as_possible = false;
  uint64_t missed_ticks = 0;
  double lateness = 0.0;   // [s]
};

struct ControllerReport {
  std::string id;
  double t = 0.0;  // [s]
  control::ControllerStatus status;
};

struct ServerInfo {
  std::string name;
  std::string version;
  uint32_t instances = 0;
  uint32_t capacity = 0;
  double rate_hz = 0.0;
  double rtf = 0.0;
  bool paused = false;
  bool as_fast_as_possible = false;
  uint64_t ticks = 0;
  uint64_t missed_ticks = 0;
  double lateness_p50 = 0.0;  // [s]
  double lateness_p99 = 0.0;  // [s]
  double load = 0.0;
  std::vector<std::string> models;
  TimeMode time_mode = TimeMode::kRealtime;  // kRealtime, kAsFastAsPossible, kLockstep, kSynchronous
  uint32_t controllers = 0;                  // registered lockstep controllers
};

// What to spawn. Unset optionals take the server's defaults.
struct SpawnOptions {
  std::string model;
  std::string id;  // empty: the server picks "<model>-<n>", unique across the servers it knows of
  // The server to spawn on. Empty: ClientOptions::server, else the least loaded server
  // (placement.h: fewest instances relative to capacity, then load, then name).
  std::string server;
  models::ParamMap params;
  models::ParamMap init;
  std::optional<double> torque_limit;     // [N m]
  std::optional<double> command_timeout;  // [s], 0 = off
  std::optional<double> rtol;
  std::optional<double> atol;
  control::Goal goal;  // NoGoal: none
};

// World timing; 0 keeps the current value.
struct RateOptions {
  double rate_hz = 0.0;
  double rtf = 0.0;
  TimeMode mode = TimeMode::kKeep;
};

}  // namespace sleigh::client
