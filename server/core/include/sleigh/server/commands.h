// Commands the core accepts. Transports translate requests and topic samples into these and
// post them to the simulation thread (ServerLoop::Post); nothing else changes the world.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "sleigh/server/config.h"
#include "sleigh/server/types.h"

namespace sleigh::server {

// Requests as the wire defines them (sleigh/protocol/requests.h), under the core's names. Spawn
// carries the core's InstanceSpec (a request's spec, or a config's fleet entry).
struct SpawnCommand { InstanceSpec spec; };
using KillCommand = protocol::KillRequest;
using ResetCommand = protocol::ResetRequest;
using SetParamsCommand = protocol::SetParamsRequest;
using ListCommand = protocol::ListRequest;

// Where a torque command came from: a request (held until changed) or the sleigh/torque
// topic (also zeroed when its writer's liveliness lapses).
enum class TorqueSource { kRequest, kTopic };
struct TorqueCommand {
  std::string id;
  double tau = 0.0;  // [N m]
  TorqueSource source = TorqueSource::kRequest;
  uint64_t answers = 0;  // the State.seq this command answers (0: none); the lockstep barrier counts it
};
using GoalCommand = protocol::GoalRequest;
// The last sleigh/torque writer of an instance went away (liveliness lapsed or deleted).
struct TorqueWriterLost { std::string id; };

// Lockstep: the world's ticks wait for this instance's controller (barrier.h).
using RegisterControllerCommand = protocol::RegisterControllerRequest;
using UnregisterControllerCommand = protocol::UnregisterControllerRequest;

// World control (handled by the loop's scheduler).
using PauseCommand = protocol::PauseRequest;
using ResumeCommand = protocol::ResumeRequest;
using StepCommand = protocol::StepRequest;  // only while paused, lockstep or synchronous
using SetRateCommand = protocol::SetRateRequest;

// What the catalogue (sleigh/instances) says about an instance of another server: `id` lives on
// `server`, or (server empty) no longer lives anywhere: killed, or its server's catalogue lease
// lapsed. Posted by the transport for entries that are not this server's own; the world keeps
// ids unique across servers with it.
struct CatalogueEntry { std::string id; std::string server; };

// A request the transport could not translate: replied to and logged as an event.
struct InvalidCommand { ErrorCode code = ErrorCode::kBadRequest; std::string message; };

// A plan the world submitted to its Planner is done (posted by ServerLoop from the planner's
// thread). Shared, because commands are copied; the world takes the plan out.
struct PlanOutcome;
struct PlanDone { std::shared_ptr<PlanOutcome> outcome; };

using Command = std::variant<SpawnCommand, KillCommand, ResetCommand, SetParamsCommand, ListCommand,
                             TorqueCommand, GoalCommand, TorqueWriterLost, PauseCommand, ResumeCommand,
                             StepCommand, SetRateCommand, InvalidCommand, PlanDone, CatalogueEntry,
                             RegisterControllerCommand, UnregisterControllerCommand>;

// A command and, for requests, where the reply goes.
struct Envelope {
  Command command;
  std::optional<RequestOrigin> origin;
};

}  // namespace sleigh::server
