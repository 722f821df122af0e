#include "commands.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdlib>

#include "sleigh/cli/args.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/protocol/overloaded.h"
#include "web_json.h"

namespace sleigh::web {
namespace {

using client::ErrorCode;
using client::RequestError;
using nlohmann::json;

[[noreturn]] void Bad(const std::string& message) {
  throw RequestError(ErrorCode::kBadRequest, message);
}

// The members of a command's body, each checked for its type.
class Body {
 public:
  Body(const std::string& command, const std::string& text) : command_(command) {
    j_ = json::parse(text.empty() ? "{}" : text, nullptr, false);
    if (!j_.is_object()) Bad(command + ": the body must be a JSON object");
  }
  bool Has(const char* key) const { return j_.contains(key) && !j_[key].is_null(); }
  std::string Text(const char* key, bool required = false) const {
    if (!Has(key)) {
      if (required) Bad(command_ + ": needs \"" + key + "\"");
      return "";
    }
    if (!j_[key].is_string()) Bad(command_ + ": \"" + key + "\" must be text");
    return j_[key].get<std::string>();
  }
  double Number(const char* key) const {
    if (!j_[key].is_number()) Bad(command_ + ": \"" + key + "\" must be a number");
    return j_[key].get<double>();
  }
  const json& operator[](const char* key) const { return j_[key]; }

 private:
  std::string command_;
  json j_;
};

control::Goal Goal(const std::string& text, const std::string& what) {
  try {
    return control::ParseGoal(text, what);
  } catch (const control::GoalSyntaxError& e) {
    throw RequestError(ErrorCode::kInvalidGoal, e.what());
  }
}

models::ParamMap Assignments(const std::string& what, const std::string& text) {
  models::ParamMap out;
  if (text.empty()) return out;
  try {
    cli::ParseAssignments(what, text, &out);
  } catch (const cli::UsageError& e) {
    throw RequestError(ErrorCode::kInvalidParameter, e.what());
  }
  return out;
}

client::TimeMode Mode(const std::string& text) {
  if (text.empty()) return client::TimeMode::kKeep;
  if (text == "realtime") return client::TimeMode::kRealtime;
  if (text == "afap") return client::TimeMode::kAsFastAsPossible;
  if (text == "lockstep") return client::TimeMode::kLockstep;
  if (text == "synchronous") return client::TimeMode::kSynchronous;
  Bad("rate: \"mode\" must be realtime, afap, lockstep or synchronous, not '" + text + "'");
}

}  // namespace

std::optional<double> ParseTorqueText(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE) return std::nullopt;
  return v;
}

Command ParseCommand(const std::string& name, const std::string& text) {
  const Body b(name, text);
  if (name == "pause" || name == "resume") return WorldCommand{name == "pause", b.Text("server")};
  if (name == "step") {
    const double ticks = b.Has("ticks") ? b.Number("ticks") : 1.0;
    if (!(ticks >= 1.0 && ticks <= 1e9) ||
        ticks != static_cast<double>(static_cast<uint64_t>(ticks)))
      Bad("step: \"ticks\" must be a whole number from 1 to 1e9");
    return StepCommand{static_cast<uint64_t>(ticks), b.Text("server")};
  }
  if (name == "rate") {
    RateCommand c;
    if (b.Has("hz")) c.rate.rate_hz = b.Number("hz");
    if (b.Has("rtf")) c.rate.rtf = b.Number("rtf");
    c.rate.mode = Mode(b.Text("mode"));
    if (c.rate.rate_hz == 0.0 && c.rate.rtf == 0.0 && c.rate.mode == client::TimeMode::kKeep)
      Bad("rate: needs \"hz\", \"rtf\" or \"mode\"");
    c.server = b.Text("server");
    return c;
  }
  if (name == "spawn") {
    SpawnCommand c;
    c.spawn.model = b.Text("model", true);
    c.spawn.id = b.Text("id");
    c.spawn.server = b.Text("server");
    c.spawn.params = Assignments("params", b.Text("params"));
    c.spawn.init = Assignments("init", b.Text("init"));
    if (b.Has("goal")) c.spawn.goal = Goal(b.Text("goal"), "goal");
    client::CheckSpawn(c.spawn);  // the library's bounds, before anything is sent
    return c;
  }
  if (name != "kill" && name != "reset" && name != "goal" && name != "torque")
    Bad("no command '" + name + "'");
  // The instance commands: the library's checks of the id and goal too, so every error of
  // this side is known here and everything RunCommand reports after this was the server's.
  const std::string id = b.Text("id", true);
  client::CheckId(id);
  if (name == "kill") return KillCommand{id};
  if (name == "reset") return ResetCommand{id};
  if (name == "goal") {
    GoalCommand c{id, Goal(b.Text("goal", true), "goal")};
    client::CheckGoal(c.goal);
    return c;
  }
  TorqueCommand c{id, 0.0};  // torque
  if (b.Has("tau") && b["tau"].is_number()) {
    c.tau = b.Number("tau");
  } else {
    const std::string typed = b.Text("tau", true);
    const std::optional<double> tau = ParseTorqueText(typed);
    if (!tau) throw RequestError(ErrorCode::kInvalidTorque, "tau: '" + typed + "' is not a number");
    c.tau = *tau;
  }
  return c;
}

Answer RunCommand(client::Client& client, const std::string& name, const std::string& body) {
  Command command;
  try {
    command = ParseCommand(name, body);
  } catch (const RequestError& e) {
    return {400, ErrorJson(e.code(), e.message(), false)};
  }
  try {
    json ok = {{"ok", true}};
    // clang-format off
    const protocol::Overloaded run{
        [&](const WorldCommand& c) { c.pause ? client.Pause(c.server) : client.Resume(c.server); },
        [&](const StepCommand& c) { ok["tick"] = client.Step(c.ticks, c.server); },
        [&](const RateCommand& c) { client.SetRate(c.rate, c.server); },
        [&](const SpawnCommand& c) { ok["id"] = client.Spawn(c.spawn); },
        [&](const KillCommand& c) { client.Kill(c.id); },
        [&](const ResetCommand& c) { client.Reset(c.id); },
        [&](const GoalCommand& c) { client.SetGoal(c.id, c.goal); },
        [&](const TorqueCommand& c) { client.Torque(c.id, c.tau); },
    };
    // clang-format on
    std::visit(run, command);
    return {200, ok.dump()};
  } catch (const RequestError& e) {
    return {e.code() == ErrorCode::kTimeout ? 504 : 422, ErrorJson(e.code(), e.message(), true)};
  } catch (const std::exception& e) {
    return {500, ErrorJson(ErrorCode::kInternal, e.what(), false)};
  }
}

}  // namespace sleigh::web
