// What the server core hands to its transport and receives from it, beyond the protocol's own
// types (sleigh/protocol/types.h, requests.h), which the core fills as they go on the wire:
// typed results, the opaque origin of a request, and the zero-copy view of a state.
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
#include "sleigh/protocol/requests.h"
#include "sleigh/protocol/types.h"

namespace sleigh::server {

using protocol::ControlMode;
using protocol::ErrorCode;
using protocol::EventKind;
using protocol::InstanceStatus;
using protocol::Op;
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
  CommandError(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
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
inline CommandError FieldError(ErrorCode code, const std::string& prefix,
                               const models::ParameterError& e) {
  return CommandError(code, prefix + e.name() + ": " + Reason(e));
}

// Who asked, opaque to the core: the transport puts what it needs to address the reply here
// (the DDS adapter: the client's request-writer GUID, its counter and the op).
struct RequestOrigin {
  std::array<uint8_t, 16> client{};
  uint64_t seq = 0;
  Op op = Op::kList;
  std::string key;  // Request.key: idempotency key, empty for none (request_keys.h)
};

// One instance's state after a tick; pointers valid only during PublishState.
struct StateView {
  const std::string* id = nullptr;
  uint64_t seq = 0;           // tick
  double t = 0.0;             // [s]
  const double* x = nullptr;  // x = [q; v], size nq + nv
  int nq = 0;
  int nv = 0;
  double tau = 0.0;     // [N m]
  double lambda = 0.0;  // [N]
  double energy = 0.0;  // [J]
  ControlMode mode = ControlMode::kNone;
  InstanceStatus status = InstanceStatus::kRunning;
};

}  // namespace sleigh::server
