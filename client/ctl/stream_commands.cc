// sleighctl echo / events: print samples as they arrive, one line each, flushed.
#include <algorithm>
#include <cstdio>
#include <map>

#include "commands.h"
#include "sleigh/ctl/output.h"

namespace sleigh::ctl {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct StreamLimits {
  long count = -1;         // stop after this many lines; -1: no limit
  double duration = -1.0;  // [s] stop after this long; < 0: no limit
};

// Reads --count N and --duration S; returns false for other options (left to the caller).
bool LimitOption(const std::string& a, cli::ArgScanner& args, StreamLimits* l) {
  if (a == "--count")
    l->count = cli::ParseCount(a, args.Value(a));
  else if (a == "--duration")
    l->duration = cli::ParseNumber(a, args.Value(a));
  else
    return false;
  return true;
}

void PrintLine(const std::string& line) {
  std::fputs(line.c_str(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

// Prints print(sample) for every sample of `stream` until the limits or an interrupt.
template <class T, class Print>
void PrintStream(Context& c, client::Stream<T>& stream, const StreamLimits& limits, Print print) {
  const auto start = Clock::now();
  long printed = 0;
  while (!*c.interrupted && (limits.count < 0 || printed < limits.count)) {
    if (limits.duration >= 0.0 &&
        Clock::now() - start >= std::chrono::duration<double>(limits.duration))
      break;
    if (auto v = stream.Next(milliseconds(100))) {
      PrintLine(print(*v));
      ++printed;
    }
  }
}

StreamLimits Limits(const char* command, cli::ArgScanner& args) {
  StreamLimits limits;
  while (!args.done()) {
    const std::string a = args.Next();
    if (!LimitOption(a, args, &limits))
      throw cli::UsageError(std::string(command) + ": unknown option '" + a + "'");
  }
  return limits;
}

}  // namespace

void Echo(Context& c, cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("echo needs an ID or --all");
  std::string id = args.Next();
  const bool all = id == "--all";
  if (all) id.clear();
  StreamLimits limits;
  std::string format = "jsonl";
  while (!args.done()) {
    const std::string a = args.Next();
    if (LimitOption(a, args, &limits)) continue;
    if (a == "--format")
      format = args.Value(a);
    else
      throw cli::UsageError("echo: unknown option '" + a + "'");
  }
  if (format != "jsonl" && format != "csv")
    throw cli::UsageError("echo: --format must be jsonl or csv");
  CheckArgs([&] { client::CheckId(id); });

  client::Client& client = c.Client();
  std::map<std::string, client::InstanceInfo> infos;  // names of each instance's state
  if (!all) {
    client.List();  // a server must answer (typed timeout otherwise)
    auto info = client.Info(id, c.options.timeout);
    if (!info)
      throw client::RequestError(client::ErrorCode::kUnknownInstance,
                                 "id: no instance '" + id + "'");
    infos[id] = *info;
  }
  auto states = client.SubscribeState(id, 64);
  if (format == "csv") {
    if (all)
      PrintLine(CommonCsvHeader());
    else {
      std::string header;
      for (const auto& col : StateColumns(infos[id])) header += (header.empty() ? "" : ",") + col;
      PrintLine(header);
    }
  }
  const auto start = Clock::now();
  auto last_sample = start;
  long printed = 0;
  while (!*c.interrupted && (limits.count < 0 || printed < limits.count)) {
    if (limits.duration >= 0.0 &&
        Clock::now() - start >= std::chrono::duration<double>(limits.duration))
      break;
    auto s = states->Next(milliseconds(100));
    if (!s) {
      // No state: a paused world and a faulted instance publish none, so silence alone ends
      // nothing. The instance leaving the catalogue (killed) does, and so does a server that no
      // longer answers (List throws TIMEOUT).
      const bool gone = !all && !client.Info(id, milliseconds(0));
      if (gone || Clock::now() - last_sample > c.options.timeout) {
        const auto ids = client.List();
        if (!all && std::find(ids.begin(), ids.end(), id) == ids.end())
          throw client::RequestError(client::ErrorCode::kUnknownInstance,
                                     "id: instance '" + id + "' is gone (killed)");
        last_sample = Clock::now();
      }
      continue;
    }
    last_sample = Clock::now();
    auto it = infos.find(s->id);
    if (it == infos.end()) {
      auto info = client.Info(s->id, milliseconds(1000));
      if (!info) continue;  // killed meanwhile
      it = infos.emplace(s->id, *info).first;
    }
    if (format == "csv" && all)
      PrintLine(CommonCsvRow(*s, it->second.server));
    else
      PrintLine(format == "csv" ? StateCsvRow(*s, it->second) : StateJson(*s, it->second));
    ++printed;
  }
}

void Events(Context& c, cli::ArgScanner& args) {
  const StreamLimits limits = Limits("events", args);
  PrintStream(c, *c.Client().SubscribeEvents(), limits, EventJson);
}

void Controller(Context& c, cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("controller needs an ID or --all");
  std::string id = args.Next();
  if (id == "--all") id.clear();
  const StreamLimits limits = Limits("controller", args);
  CheckArgs([&] { client::CheckId(id); });
  PrintStream(c, *c.Client().SubscribeControllerStatus(id), limits, ControllerJson);
}

void Topic(Context& c, cli::ArgScanner& args) {
  if (args.done()) throw cli::UsageError("topic needs a NAME (" + TopicNames() + ")");
  const std::string name = args.Next();
  const StreamLimits limits = Limits("topic", args);
  bool known = false;
  // Every stream type of the protocol, found by its topic's name.
  std::apply(
      [&](const auto&... tag) {
        auto one = [&](const auto& t) {
          using T = std::decay_t<decltype(t)>;
          if (known || name != std::string(T::kTopic).substr(std::string("sleigh/").size())) return;
          known = true;
          PrintStream(c, *c.Client().Subscribe<T>(), limits,
                      [](const T& v) { return TopicJson(v); });
        };
        (one(tag), ...);
      },
      protocol::Streams{});
  if (!known) throw cli::UsageError("topic: unknown topic '" + name + "' (" + TopicNames() + ")");
}

std::string TopicNames() {
  std::string names;
  std::apply(
      [&](const auto&... tag) {
        ((names +=
          (names.empty() ? "" : ", ") +
          std::string(std::decay_t<decltype(tag)>::kTopic).substr(std::string("sleigh/").size())),
         ...);
      },
      protocol::Streams{});
  return names;
}

// A table of the newest state of every instance, printed every --period seconds.
void Watch(Context& c, cli::ArgScanner& args) {
  StreamLimits limits;
  double period = 1.0;
  while (!args.done()) {
    const std::string a = args.Next();
    if (LimitOption(a, args, &limits)) continue;
    if (a == "--period")
      period = cli::ParseNumber(a, args.Value(a));
    else
      throw cli::UsageError("watch: unknown option '" + a + "'");
  }
  if (!(period > 0.0)) throw cli::UsageError("watch: --period must be > 0");
  client::Client& client = c.Client();
  client.List();
  auto states = client.SubscribeState("", 1);
  std::map<std::string, client::State> latest;
  const auto start = Clock::now();
  auto next =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
  long printed = 0;
  while (!*c.interrupted && (limits.count < 0 || printed < limits.count)) {
    if (limits.duration >= 0.0 &&
        Clock::now() - start >= std::chrono::duration<double>(limits.duration))
      break;
    if (auto s = states->Next(milliseconds(50))) latest[s->id] = *s;
    if (Clock::now() < next) continue;
    next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    // The rows are the instances the catalogue holds now: a killed one leaves the table with
    // its dispose (its last state would otherwise stay forever); one whose entry has not
    // arrived yet waits for the next period.
    std::map<std::string, client::InstanceInfo> alive;
    for (auto& info : client.CatalogueNow()) alive.emplace(info.id, std::move(info));
    std::string table;
    for (auto it = latest.begin(); it != latest.end();) {
      const auto info = alive.find(it->first);
      if (info == alive.end()) {
        it = latest.erase(it);
        continue;
      }
      table += WatchRow(it->second, info->second);
      ++it;
    }
    PrintLine(WatchHeader() + "\n" + table.substr(0, table.empty() ? 0 : table.size() - 1));
    ++printed;
  }
}

}  // namespace sleigh::ctl
