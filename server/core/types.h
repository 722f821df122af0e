// What the server core hands to its transport and receives from it. Plain data, no DDS.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"

namespace sleigh::server {

using protocol::ControlMode;
using protocol::ErrorCode;
using protocol::EventKind;
using protocol::InstanceStatus;
using protocol::Severity;
using protocol::TimeMode;

// The outcome of one command: OK or a typed error with a one-line message.
struct Result {
  ErrorCode code = ErrorCode::kOk;
  std::string message;
  bool ok() const { return code == ErrorCode::kOk; }
};

// A rejected command inside the core; turned into a Result where the command is handled.
// `message` names the field first ("params.m: must be > 0, got -1").
class CommandError : public std::runtime_error {
 public:
  CommandError(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

// "must be > 0, got -1" from ParameterError("m", "must be > 0, got -1").
inline std::string Reason(const models::ParameterError& e) {
  const std::string what = e.what();
  const std::string prefix = "parameter '" + e.name() + "': ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}
// CommandError with message "<prefix><name>: <reason>".
inline CommandError FieldError(ErrorCode code, const std::string& prefix, const models::ParameterError& e) {
  return CommandError(code, prefix + e.name() + ": " + Reason(e));
}

// Who asked, opaque to the core: the transport puts what it needs to address the reply here
// (the DDS adapter: the client's request-writer GUID, its counter and the op).
struct RequestOrigin {
  std::array<uint8_t, 16> client{};
  uint64_t seq = 0;
  int op = 0;
};

struct ReplyData {
  Result result;
  std::string id;                // spawn: the new instance's id
  std::vector<std::string> ids;  // list: the fleet in order
  uint64_t tick = 0;             // filled by the core
  double sim_time = 0.0;         // [s] filled by the core
};

// One instance's state after a tick; pointers valid only during PublishState.
struct StateView {
  const std::string* id = nullptr;
  uint64_t seq = 0;         // tick
  double t = 0.0;           // [s]
  const double* x = nullptr;  // x = [q; v], size nq + nv
  int nq = 0;
  int nv = 0;
  double tau = 0.0;         // [N m]
  double lambda = 0.0;      // [N]
  double energy = 0.0;      // [J]
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;
};

// A catalogue entry: published on spawn and on every change of mode, status or parameters.
struct InstanceSnapshot {
  std::string id;
  std::string model;
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;
  std::string status_reason;
  models::ParamMap params;
  std::vector<std::string> shape_names;     // q[3..]
  std::vector<std::string> velocity_names;  // v
  bool actuated = false;
  double torque_limit = 0.0;     // [N m]
  double command_timeout = 0.0;  // [s]
  double spawned_at = 0.0;       // [s] simulated
};

struct EventRecord {
  uint64_t seq = 0;          // from 1
  double sim_time = 0.0;     // [s]
  double wall_time = 0.0;    // [s] since the server started
  Severity severity = Severity::kInfo;
  EventKind kind = EventKind::kWorldChanged;
  ErrorCode code = ErrorCode::kOk;
  std::string id;            // instance, empty for world events
  std::string text;
};

struct ClockSample {
  uint64_t tick = 0;
  double sim_time = 0.0;     // [s]
  double wall_time = 0.0;    // [s]
  double rate_hz = 0.0;
  double rtf = 0.0;
  bool paused = false;
  bool as_fast_as_possible = false;
  uint64_t missed_ticks = 0;
  double lateness = 0.0;     // [s]
};

struct ServerSnapshot {
  std::string name;
  int instances = 0;
  int capacity = 0;
  double rate_hz = 0.0;
  double rtf = 0.0;
  bool paused = false;
  bool as_fast_as_possible = false;
  uint64_t ticks = 0;
  uint64_t missed_ticks = 0;
  double lateness_p50 = 0.0;  // [s]
  double lateness_p99 = 0.0;  // [s]
  double load = 0.0;          // busy fraction of the wall time
  std::vector<std::string> models;
  TimeMode time_mode = TimeMode::kRealtime;  // realtime, as fast as possible, lockstep, synchronous
  int controllers = 0;        // registered lockstep controllers
};

}  // namespace sleigh::server
