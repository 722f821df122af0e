// The page's commands: POST /api/<name> with a JSON object, answered with a JSON object. Each
// is one client library call, so each rejection is the server's typed error (RequestError):
//   pause, resume        {"server"?}
//   step                 {"ticks": N, "server"?}
//   rate                 {"hz"?, "rtf"?, "mode"?: "realtime"|"afap"|"lockstep"|"synchronous",
//   "server"?} spawn                {"model", "id"?, "goal"?: grammar text, "params"?: "k=v,..",
//   "init"?, "server"?} kill, reset          {"id"} goal                 {"id", "goal": grammar
//   text (sleigh/control/goal_grammar.h), e.g.
//                         "path:waypoints:0,0;5,2;9,-1"}
//   torque               {"id", "tau": a number, or the text typed in the box ("nan" is sent
//                         as NaN: the server answers INVALID_TORQUE)}
// Answers: {"ok":true[,"id"|"tick"]} (HTTP 200); a server's rejection
// {"ok":false,"code":..,"message":..,"sent":true} (422; TIMEOUT: 504); a command that could not
// be made from what the page sent, the same with "sent":false (400), with the code the client
// library gives such values before sending (INVALID_GOAL for goal text that does not parse,
// INVALID_PARAMETER for a k=v list, BAD_REQUEST for the rest).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "sleigh/client/client.h"

namespace sleigh::web {

struct WorldCommand {  // pause or resume
  bool pause = true;
  std::string server;
};
struct StepCommand {
  uint64_t ticks = 1;
  std::string server;
};
struct RateCommand {
  client::RateOptions rate;
  std::string server;
};
struct SpawnCommand {
  client::SpawnOptions spawn;
};
struct KillCommand {
  std::string id;
};
struct ResetCommand {
  std::string id;
};
struct GoalCommand {
  std::string id;
  control::Goal goal;
};
struct TorqueCommand {
  std::string id;
  double tau = 0.0;
};
using Command = std::variant<WorldCommand, StepCommand, RateCommand, SpawnCommand, KillCommand,
                             ResetCommand, GoalCommand, TorqueCommand>;

// Throws client::RequestError (nothing sent) for an unknown name, a body that is not a JSON
// object, a missing or mistyped field, or a value that does not parse.
Command ParseCommand(const std::string& name, const std::string& body);

// "nan", "-0.5", "1e3": the whole text as a number (strtod: nan and inf included); nullopt for
// anything else. The torque box's text goes through this, so NaN reaches the server's check.
std::optional<double> ParseTorqueText(const std::string& text);

struct Answer {
  int status = 200;  // HTTP
  std::string body;  // JSON
};
// Parses and runs the command on `client`, turning every rejection into an Answer.
Answer RunCommand(client::Client& client, const std::string& name, const std::string& body);

}  // namespace sleigh::web
