// The one JSON adapter of sleighd: reads --config FILE into a ServerConfig and validates it,
// including every fleet entry against the model catalogue, before anything starts.
//
//   {
//     "name": "lab", "rate_hz": 100, "rtf": 1, "as_fast_as_possible": false, "paused": false,
//     "time_mode": "realtime", "lockstep_timeout": 5,
//     "state_decimation": 1, "status_decimation": 10, "capacity": 10000,
//     "defaults": {"torque_limit": 100, "command_timeout": 0, "rtol": 1e-8, "atol": 1e-10,
//     "max_steps": 5000}, "dds": {"domain": 0, "config": "cyclonedds-loopback.xml"}, "state_dir":
//     "state", "checkpoint_period": 1, "security": {"dir": "identities/sim1"}, "fleet": [
//       {"id": "v1", "model": "viscous", "params": {"c": 1}, "init": {"u": 0.1},
//        "torque_limit": 5, "command_timeout": 0.5, "rtol": 1e-8, "atol": 1e-10, "max_steps": 5000,
//        "goal": "speed:v=0.3"}
//     ]
//   }
// Every key is optional; unknown keys are errors (they are usually typos), and so is a key given
// twice in one object (which one would win?). A file is at most 1 MiB; a number beyond a double
// (1e400) is an error naming its field; every value's range is the catalogue's
// (sleigh/models/limits.h, `sleighctl models`). "goal" uses the goal
// grammar of `sleighctl goal` (sleigh/control/goal_grammar.h). A relative "dds.config" path is
// relative to the config file, and so are a relative "state_dir" (crash recovery:
// server/README.md, "Crash recovery") and "security.dir" (a DDS Security identity directory,
// security/README.md; --security overrides it). "name" must be unique among the servers of a DDS
// domain (it routes requests and owns catalogue entries); left out (or ""), sleighd uses
// "sleighd-<host>-<pid>"; --name overrides it.
#pragma once

#include <stdexcept>
#include <string>

#include "sleigh/server/config.h"

namespace sleigh::server {

// A bad config: what() is one line naming the field, e.g. "fleet[1].params.m: must be > 0".
class ConfigError : public std::runtime_error {
 public:
  // The message is cut to kMaxMessage bytes (on a character boundary): an error about a 10 MB
  // value must not echo it in full.
  explicit ConfigError(const std::string& message);
  static constexpr size_t kMaxMessage = 300;
};

ServerConfig LoadConfig(const std::string& path);
// `base_dir` resolves a relative dds.config.
ServerConfig ParseConfig(const std::string& json_text, const std::string& base_dir);
// "realtime", "lockstep" or "synchronous"; ConfigError naming `field` otherwise.
protocol::TimeMode TimeModeOf(const std::string& text, const std::string& field);
// Builds every fleet entry once (without starting anything) so that a bad one is reported at load.
void CheckFleet(const ServerConfig& config);

}  // namespace sleigh::server
