// What the client library hands to its users: the protocol's own types (sleigh/protocol/types.h,
// requests.h), re-exported here, and the options of the calls. No DDS types.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sleigh/control/controller.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"
#include "sleigh/protocol/requests.h"
#include "sleigh/protocol/types.h"

namespace sleigh::client {

using protocol::ControlMode;
using protocol::ErrorCode;
using protocol::EventKind;
using protocol::InstanceStatus;
using protocol::Severity;
using protocol::TimeMode;

using protocol::Clock;             // sleigh/clock
using protocol::ControllerReport;  // sleigh/controller
using protocol::Event;             // sleigh/events
using protocol::InstanceInfo;      // sleigh/instances: one entry of the fleet catalogue
using protocol::ServerInfo;        // sleigh/servers
using protocol::State;             // sleigh/state

// A request the server rejected (code = its typed error), or no answer in time (kTimeout).
// what() is one line: "INVALID_TORQUE: tau: must be finite, got nan".
class RequestError : public std::runtime_error {
 public:
  RequestError(ErrorCode code, const std::string& message)
      : std::runtime_error(std::string(protocol::ToString(code)) + ": " + message),
        code_(code),
        message_(message) {}
  ErrorCode code() const { return code_; }
  const std::string& message() const { return message_; }  // without the code

 private:
  ErrorCode code_;
  std::string message_;
};

// What to spawn: the request's spec (id, model, params, init, limits, tolerances, goal; unset
// optionals take the server's defaults) and where.
struct SpawnOptions : protocol::SpawnSpec {
  // The server to spawn on. Empty: ClientOptions::server, else the least loaded server
  // (placement.h: fewest instances relative to capacity, then load, then name).
  std::string server;
};

// World timing: rate_hz, rtf (0 keeps the current value) and the time mode (kKeep keeps it).
using RateOptions = protocol::SetRateRequest;

}  // namespace sleigh::client
