// The fleet and simulated time, driven by the simulation thread: applies fleet commands with
// typed results, advances every instance one tick, and publishes through the Transport.
// No clocks and no threads here: the caller passes dt and the wall time (ServerLoop in sleighd,
// the test directly), so the core is deterministic under test.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "commands.h"
#include "config.h"
#include "fleet.h"
#include "transport.h"

namespace sleigh::server {

class World {
 public:
  World(const ServerConfig& config, Transport& transport);

  // Spawns config.fleet in order. Throws CommandError "fleet[i].<field>: ..." on the first
  // entry that cannot be spawned (nothing of it is left in the fleet).
  void SpawnFleet(double wall_now);

  // Fleet commands: spawn, kill, reset, set params, list, torque, goal, torque writer lost and
  // invalid. A rejected command changes nothing, gets an EV_COMMAND_REJECTED event and, for a
  // request, a reply with the error code. World control (pause, resume, step, rate) is the
  // loop's; handed here it is rejected as BAD_REQUEST.
  void Handle(const Envelope& envelope, double wall_now);

  // One tick: the command watchdogs, then every running instance advances from sim_time() to
  // sim_time() + dt [s] (in fleet order; a fault stops only that instance), then states,
  // controller status and catalogue changes are published.
  void Tick(double dt, double wall_now);

  // Events and replies stamped with the current tick and times.
  void Emit(Severity severity, EventKind kind, ErrorCode code, const std::string& id,
            const std::string& text, double wall_now);
  void Reply(const RequestOrigin& origin, ReplyData reply);
  // An error for `origin` (if any) and an EV_COMMAND_REJECTED event.
  void Reject(const std::optional<RequestOrigin>& origin, const std::string& id, const Result& result,
              double wall_now);

  // When the world moves again after a pause (resume, or a step): watchdogs count from now.
  void RestartWatchdogs(double wall_now);

  uint64_t tick() const { return tick_; }
  double sim_time() const { return sim_time_; }
  const Fleet& fleet() const { return fleet_; }
  const ServerConfig& config() const { return config_; }
  Transport& transport() { return transport_; }

 private:
  ReplyData Spawn(const InstanceSpec& spec, double wall_now);
  Instance& Require(const std::string& id);
  void Publish(Instance& instance);  // catalogue entry + current state

  ServerConfig config_;
  Transport& transport_;
  Fleet fleet_;
  uint64_t tick_ = 0;
  double sim_time_ = 0.0;  // [s]
  uint64_t event_seq_ = 0;
};

}  // namespace sleigh::server
