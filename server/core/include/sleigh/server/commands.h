// Commands the core accepts. Transports translate requests and topic samples into these and
// post them to the simulation thread (ServerLoop::Post); nothing else changes the world.
//
// Three kinds, each a variant of its own, so that whoever handles a kind visits it with an
// exhaustive overload set (sleigh/protocol/overloaded.h): a new alternative without a handler
// is a compile error, never a runtime BAD_REQUEST.
//   FleetCommand  about the instances: the World's (world.h)
//   WorldControl  about simulated time: the ServerLoop's scheduler (server_loop.h)
//   Notice        from inside the server: a finished plan, another server's catalogue entry, a
//                 request or sample the transport could not translate: the World's
// The loop visits Command and hands each kind to its owner; the World never sees world control.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "sleigh/server/config.h"
#include "sleigh/server/types.h"

namespace sleigh::server {

// Requests as the wire defines them (sleigh/protocol/requests.h), under the core's names: the
// core's commands are not all requests (a torque or goal sample of a topic, a config's fleet
// entry, a lost torque writer), so the core names each by what it does, and the alias says
// where it comes from. Spawn carries the core's InstanceSpec (a request's spec, or a config's
// fleet entry); torque its source and the state it answers.
struct SpawnCommand {
  InstanceSpec spec;
};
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
  uint64_t answers =
      0;  // the State.seq this command answers (0: none); the lockstep barrier counts it
};
using GoalCommand = protocol::GoalRequest;
// The last sleigh/torque writer of an instance went away (liveliness lapsed or deleted). A fleet
// command, not a notice: it is about one instance and stays in order with that instance's torque
// samples (a loss that overtook a torque waiting behind a plan would leave a dead writer's
// torque held).
struct TorqueWriterLost {
  std::string id;
};

// Lockstep: the world's ticks wait for this instance's controller (barrier.h).
using RegisterControllerCommand = protocol::RegisterControllerRequest;
using UnregisterControllerCommand = protocol::UnregisterControllerRequest;

using FleetCommand = std::variant<SpawnCommand, KillCommand, ResetCommand, SetParamsCommand,
                                  ListCommand, TorqueCommand, GoalCommand, TorqueWriterLost,
                                  RegisterControllerCommand, UnregisterControllerCommand>;

// World control (handled by the loop's scheduler).
using PauseCommand = protocol::PauseRequest;
using ResumeCommand = protocol::ResumeRequest;
using StepCommand = protocol::StepRequest;  // only while paused, lockstep or synchronous
using SetRateCommand = protocol::SetRateRequest;

using WorldControl = std::variant<PauseCommand, ResumeCommand, StepCommand, SetRateCommand>;

// What the catalogue (sleigh/instances) says about an instance of another server: `id` lives on
// `server`, or (server empty) no longer lives anywhere: killed, or its server's catalogue lease
// lapsed. Posted by the transport for entries that are not this server's own; the world keeps
// ids unique across servers with it (foreign_ids.h).
struct CatalogueEntry {
  std::string id;
  std::string server;
  double spawned_utc = 0.0;  // [s] UTC when that server spawned it (InstanceInfo.spawned_utc)
};

// A request (or sample) the transport could not translate: replied to and logged as an event.
struct InvalidCommand {
  ErrorCode code = ErrorCode::kBadRequest;
  std::string message;
};

// A plan the world submitted to its Planner is done (posted by ServerLoop from the planner's
// thread). Shared, because commands are copied; the world takes the plan out.
struct PlanOutcome;
struct PlanDone {
  std::shared_ptr<PlanOutcome> outcome;
};

using Notice = std::variant<PlanDone, CatalogueEntry, InvalidCommand>;

// Any command; constructible from any alternative of the three kinds (each type is in one kind
// only), so a transport writes Envelope{TorqueCommand{...}, origin}.
using Command = std::variant<FleetCommand, WorldControl, Notice>;

// A command and, for requests, where the reply goes.
struct Envelope {
  Command command;
  std::optional<RequestOrigin> origin;
};

}  // namespace sleigh::server
