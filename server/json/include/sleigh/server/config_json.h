// The one JSON adapter of sleighd: reads --config FILE into a ServerConfig and validates it,
// including every fleet entry against the model catalogue, before anything starts.
//
//   {
//     "name": "lab", "rate_hz": 100, "rtf": 1, "as_fast_as_possible": false, "paused": false,
//     "time_mode": "realtime", "lockstep_timeout": 5,
//     "state_decimation": 1, "status_decimation": 10, "capacity": 10000,
//     "defaults": {"torque_limit": 100, "command_timeout": 0, "rtol": 1e-8, "atol": 1e-10, "max_steps": 100000},
//     "dds": {"domain": 0, "config": "cyclonedds-loopback.xml"},
//     "security": {"dir": "identities/sim1"},
//     "fleet": [
//       {"id": "v1", "model": "viscous", "params": {"c": 1}, "init": {"u": 0.1},
//        "torque_limit": 5, "command_timeout": 0.5, "rtol": 1e-8, "atol": 1e-10, "max_steps": 100000,
//        "goal": "speed:v=0.3"}
//     ]
//   }
// Every key is optional; unknown keys are errors (they are usually typos). "goal" uses the goal
// grammar of `sleighctl goal` (sleigh/control/goal_grammar.h). A relative "dds.config" or
// "security.dir" path is relative to the config file ("security.dir": a DDS Security identity
// directory, security/README.md; --security overrides it). "name" must be unique among the servers of a DDS domain (it
// routes requests and owns catalogue entries); left out (or ""), sleighd uses
// "sleighd-<host>-<pid>"; --name overrides it.
#pragma once

#include <stdexcept>
#include <string>

#include "sleigh/server/config.h"

namespace sleigh::server {

// A bad config: what() is one line naming the field, e.g. "fleet[1].params.m: must be > 0".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

ServerConfig LoadConfig(const std::string& path);
// `base_dir` resolves a relative dds.config.
ServerConfig ParseConfig(const std::string& json_text, const std::string& base_dir);
// "realtime", "lockstep" or "synchronous"; ConfigError naming `field` otherwise.
protocol::TimeMode TimeModeOf(const std::string& text, const std::string& field);
// Builds every fleet entry once (without starting anything) so that a bad one is reported at load.
void CheckFleet(const ServerConfig& config);

}  // namespace sleigh::server
