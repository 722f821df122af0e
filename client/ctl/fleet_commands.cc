// sleighctl spawn / kill / list / reset / set / torque / goal / pause / resume / step / rate /
// server.
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "commands.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/ctl/output.h"
#include "sleigh/models/limits.h"

namespace sleigh::ctl {
namespace {

void NoMoreArgs(const char* command, cli::ArgScanner& args) {
  if (!args.done())
    throw cli::UsageError(std::string(command) + ": unexpected argument '" + args.Next() + "'");
}

std::string Required(const char* command, const char* what, cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError(std::string(command) + " needs " + what);
  return args.Next();
}

}  // namespace

double ParseAnyNumber(const std::string& what, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0')
    throw cli::UsageError(what + ": '" + text + "' is not a number");
  // ERANGE: an overflow (HUGE_VAL) is out of range; an underflow (4.9e-324, a denormal) is a
  // number.
  if (errno == ERANGE && std::abs(v) > 1.0)
    throw cli::UsageError(what + ": '" + text + "' is out of range");
  return v;
}

namespace {

double ParseInRange(const std::string& what, const std::string& text, const models::Limit& limit) {
  const double v = ParseAnyNumber(what, text);
  if (!models::Within(limit, v))
    throw cli::UsageError(what + ": must be in " + models::RangeText(limit) + ", got " +
                          models::FormatValue(v));
  return v;
}

}  // namespace

void Spawn(Context& c, cli::ArgScanner& args) {
  client::SpawnOptions o;
  o.model = Required("spawn", "a MODEL (see 'sleighctl models')", args);
  while (!args.done()) {
    const std::string a = args.Next();
    if (a == "--id")
      o.id = args.Value(a);
    else if (a == "--on")
      o.server = args.Value(a);
    else if (a == "--param")
      cli::ParseAssignments(a, args.Value(a), &o.params);
    else if (a == "--init")
      cli::ParseAssignments(a, args.Value(a), &o.init);
    else if (a == "--torque-limit")
      o.torque_limit = ParseAnyNumber(a, args.Value(a));
    else if (a == "--command-timeout")
      o.command_timeout = ParseAnyNumber(a, args.Value(a));
    else if (a == "--rtol")
      o.rtol = ParseAnyNumber(a, args.Value(a));
    else if (a == "--atol")
      o.atol = ParseAnyNumber(a, args.Value(a));
    else if (a == "--goal")
      o.goal = control::ParseGoal(args.Value(a));
    else
      throw cli::UsageError("spawn: unknown option '" + a + "'");
  }
  CheckArgs([&] { client::CheckSpawn(o); });
  std::printf("%s\n", c.Client().Spawn(o).c_str());
}

void Kill(Context& c, cli::ArgScanner& args) {
  const std::string id = Required("kill", "an ID", args);
  NoMoreArgs("kill", args);
  CheckArgs([&] { client::CheckId(id); });
  c.Client().Kill(id);
}

void List(Context& c, cli::ArgScanner& args) {
  std::string format = "table";
  while (!args.done()) {
    const std::string a = args.Next();
    if (a == "--format")
      format = args.Value(a);
    else
      throw cli::UsageError("list: unknown option '" + a + "'");
  }
  if (format != "table" && format != "jsonl")
    throw cli::UsageError("list: --format must be table or jsonl");
  const auto fleet = c.Client().Catalogue();
  std::string out;
  if (format == "jsonl") {
    for (const auto& i : fleet) out += InstanceJson(i) + "\n";
  } else {
    out = InstanceTable(fleet);
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
}

void Reset(Context& c, cli::ArgScanner& args) {
  const std::string id = Required("reset", "an ID", args);
  models::ParamMap init;
  while (!args.done()) {
    const std::string a = args.Next();
    if (a == "--init")
      cli::ParseAssignments(a, args.Value(a), &init);
    else
      throw cli::UsageError("reset: unknown option '" + a + "'");
  }
  CheckArgs([&] {
    client::CheckId(id);
    client::CheckValues("init", init);
  });
  c.Client().Reset(id, init);
}

void Set(Context& c, cli::ArgScanner& args) {
  const std::string id = Required("set", "an ID", args);
  models::ParamMap params;
  while (!args.done()) {
    const std::string a = args.Next();
    if (a == "--param")
      cli::ParseAssignments(a, args.Value(a), &params);
    else
      throw cli::UsageError("set: unknown option '" + a + "'");
  }
  if (params.empty()) throw cli::UsageError("set: needs at least one --param k=v");
  CheckArgs([&] {
    client::CheckId(id);
    client::CheckValues("params", params);
  });
  c.Client().SetParams(id, params);
}

void Torque(Context& c, cli::ArgScanner& args) {
  const std::string id = Required("torque", "an ID", args);
  const double tau = ParseAnyNumber("torque VALUE", Required("torque", "a VALUE [N m]", args));
  NoMoreArgs("torque", args);
  CheckArgs([&] { client::CheckId(id); });
  c.Client().Torque(id, tau);
}

void Goal(Context& c, cli::ArgScanner& args) {
  const std::string id = Required("goal", "an ID", args);
  const control::Goal goal =
      control::ParseGoal(Required("goal", "a goal (e.g. speed:v=0.3)", args));
  NoMoreArgs("goal", args);
  CheckArgs([&] {
    client::CheckId(id);
    client::CheckGoal(goal);
  });
  c.Client().SetGoal(id, goal);
}

void Pause(Context& c, cli::ArgScanner& args) {
  NoMoreArgs("pause", args);
  c.Client().Pause();
}

void Resume(Context& c, cli::ArgScanner& args) {
  NoMoreArgs("resume", args);
  c.Client().Resume();
}

void Step(Context& c, cli::ArgScanner& args) {
  const long n = cli::ParseCount("step N", Required("step", "a tick count N", args));
  NoMoreArgs("step", args);
  std::printf("%llu\n", static_cast<unsigned long long>(c.Client().Step(static_cast<uint64_t>(n))));
}

void Rate(Context& c, cli::ArgScanner& args) {
  client::RateOptions r;
  bool any = false;
  while (!args.done()) {
    const std::string a = args.Next();
    any = true;
    // On the wire 0 keeps the current value: a 0 here would do nothing, silently.
    if (a == "--hz")
      r.rate_hz = ParseInRange(a, args.Value(a), models::kRateHz);
    else if (a == "--rtf")
      r.rtf = ParseInRange(a, args.Value(a), models::kRtf);
    else if (a == "--realtime")
      r.mode = client::TimeMode::kRealtime;
    else if (a == "--afap")
      r.mode = client::TimeMode::kAsFastAsPossible;
    else if (a == "--lockstep")
      r.mode = client::TimeMode::kLockstep;
    else if (a == "--synchronous")
      r.mode = client::TimeMode::kSynchronous;
    else
      throw cli::UsageError("rate: unknown option '" + a + "'");
  }
  if (!any)
    throw cli::UsageError(
        "rate needs --hz HZ, --rtf R, --realtime, --afap, --lockstep or --synchronous");
  c.Client().SetRate(r);
}

void Server(Context& c, cli::ArgScanner& args) {
  NoMoreArgs("server", args);
  const auto servers = c.Client().Servers(c.options.timeout);
  if (servers.empty())
    throw client::RequestError(client::ErrorCode::kTimeout, "no ServerInfo on sleigh/servers");
  for (const auto& info : servers) std::printf("%s\n", ServerJson(info).c_str());
}

}  // namespace sleigh::ctl
