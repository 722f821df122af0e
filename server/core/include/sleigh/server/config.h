// sleighd's configuration as plain structs with defaults. JSON lives in one adapter
// (server/config_json.h); the core only sees these structs, validated once at load.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sleigh/control/goal.h"
#include "sleigh/models/limits.h"
#include "sleigh/models/params.h"
#include "sleigh/protocol/codes.h"
#include "sleigh/protocol/requests.h"
#include "sleigh/sim/integrator.h"

namespace sleigh::server {

// One instance to spawn: a spawn request's spec plus what only a configuration sets. Unset
// optionals take the server's defaults.
struct InstanceSpec : protocol::SpawnSpec {
  std::optional<long> max_steps;  // CVODE internal steps allowed per tick
};

// The integrator's options of an instance by default: CVODE's, with the work budget of
// models/limits.h (kDefaultMaxSteps steps per tick; the integrator's own default of 100000 let
// one instance hold up the fleet for seconds).
inline sim::IntegratorOptions DefaultInstanceIntegrator() {
  sim::IntegratorOptions o;
  o.max_steps_per_call = models::kDefaultMaxSteps;
  return o;
}

// What an instance gets when its spec leaves a field unset.
struct InstanceDefaults {
  double torque_limit = 100.0;   // [N m]
  double command_timeout = 0.0;  // [s] 0 = off
  sim::IntegratorOptions integrator = DefaultInstanceIntegrator();
};

struct ServerConfig {
  // Server name on the wire (Clock, Event, ServerInfo, InstanceInfo.server, Request.server),
  // <= 31 chars; unique among the servers of a domain. Empty: sleighd picks
  // "sleighd-<host>-<pid>" (DefaultServerName in main.cc).
  std::string name;
  double rate_hz = 100.0;  // [1/s] wall tick rate
  double rtf = 1.0;        // real-time factor: sim dt per tick = rtf / rate_hz
  bool as_fast_as_possible = false;
  // kRealtime (as_fast_as_possible says which pace), kLockstep (ticks only on step requests) or
  // kSynchronous (a tick as soon as every registered controller answered); see barrier.h.
  protocol::TimeMode time_mode = protocol::TimeMode::kRealtime;
  // [s] wall: a registered lockstep controller that has not answered for this long is dropped
  // (one that dies is dropped earlier, after its torque writer's lease). 0 = never.
  double lockstep_timeout = 5.0;
  bool start_paused = false;
  int state_decimation = 1;    // publish each instance's state every N ticks
  int status_decimation = 10;  // publish controller status every N ticks
  int capacity = 10000;        // most instances one server hosts
  InstanceDefaults defaults;
  std::vector<InstanceSpec> fleet;  // spawned at start, in this order (unless restored)
  // Crash recovery (checkpoint.h): the directory of the fleet's checkpoint, written every
  // checkpoint_period [s wall] (0 < period <= 1) and restored at start in place of `fleet`.
  // Empty: no checkpoints (sleighd --state-dir sets it too).
  std::string state_dir;
  double checkpoint_period = 1.0;
  // DDS (used by main, not by the core).
  int domain = 0;
  std::string dds_config;  // Cyclone config URI or path; empty: CYCLONEDDS_URI or built-in loopback
  std::string security_dir;  // DDS Security identity directory (security/README.md); empty: off
};

// Throws models::ParameterError naming the field (e.g. "rate_hz"). Fleet entries are checked by
// CheckInstanceSpec (they need the models).
void Validate(const ServerConfig& config);

// The built-in fleet when sleighd gets no --config: "cruiser", a viscous sleigh on a speed goal
// of 0.3 m/s; "circler", one following the circle of radius 10 about the origin (Fig. 4.2's
// parameters and start); "tumbler", a passive model showing free dynamics (passive_rotor when
// the catalogue has it, else a Chaplygin sleigh). Goals this build
// cannot plan yet fall back to the open-loop periodic input of Fig. 3.1; each fallback is
// described in *notes for the log.
ServerConfig DefaultConfig(std::vector<std::string>* notes);

}  // namespace sleigh::server
