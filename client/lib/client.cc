// The public face of libsleigh_client: the checks a request makes before anything is sent, and
// Client, which composes the session (session.h: DDS, request/reply, waits), the routing rules
// (routing.h: which server a request goes to) and the streams (streams.h).
#include "sleigh/client/client.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <variant>

#include "routing.h"
#include "session.h"
#include "sleigh/models/limits.h"
#include "sleigh/wire/translate.h"
#include "streams.h"

namespace sleigh::client {
namespace {

using std::chrono::milliseconds;

// Checks that a string fits its IDL bound, so that nothing is cut silently.
void Fits(const std::string& field, const std::string& text, size_t bound) {
  if (text.size() > bound)
    throw RequestError(ErrorCode::kInvalidParameter,
                       field + ": longer than " + std::to_string(bound) + " characters");
}

}  // namespace

void CheckId(const std::string& id) { Fits("id", id, 63); }

void CheckValues(const std::string& field, const models::ParamMap& values) {
  if (values.size() > 32)
    throw RequestError(ErrorCode::kInvalidParameter, field + ": at most 32 entries");
  for (const auto& [name, value] : values) {
    Fits(field + "." + name, name, 31);
    // The catalogue's envelope of every parameter and state entry (models/limits.h).
    try {
      models::RequireMagnitude(field + "." + name, value);
    } catch (const models::ParameterError& e) {
      throw RequestError(field == "init" ? ErrorCode::kInvalidState : ErrorCode::kInvalidParameter,
                         e.name() + ": " + std::string(e.what()).substr(e.name().size() + 14));
    }
  }
}

namespace {

// An optional spawn option within its range of the catalogue.
void CheckLimit(const std::optional<double>& value, const models::Limit& limit) {
  if (value && !models::Within(limit, *value))
    throw RequestError(ErrorCode::kInvalidParameter, std::string(limit.name) + ": must be in " +
                                                         models::RangeText(limit) + ", got " +
                                                         models::FormatValue(*value));
}

}  // namespace

// The goal on the wire; throws RequestError(kInvalidGoal) for more waypoints than the bound.
void CheckGoal(const control::Goal& goal) {
  wire::WireGoal w;
  try {
    wire::ToWire(goal, &w);
  } catch (const std::invalid_argument& e) {
    throw RequestError(ErrorCode::kInvalidGoal, e.what());
  }
}

void CheckSpawn(const SpawnOptions& o) {
  CheckId(o.id);
  if (!o.id.empty())
    if (const std::string error = models::IdError(o.id); !error.empty())
      throw RequestError(ErrorCode::kInvalidParameter, "id: " + error);
  CheckLimit(o.torque_limit, models::kTorqueLimit);
  CheckLimit(o.command_timeout, models::kCommandTimeout);
  CheckLimit(o.rtol, models::kRtol);
  CheckLimit(o.atol, models::kAtol);
  Fits("model", o.model, 31);
  Fits("server", o.server, 31);
  CheckValues("params", o.params);
  CheckValues("init", o.init);
  CheckGoal(o.goal);
}

// Several servers, one fleet: every request is addressed to one server by name, chosen by a
// rule of routing.h from the snapshots the session reads; List asks every server.
struct Client::Impl {
  explicit Impl(ClientOptions o) : session(std::move(o)), streams(session) {}

  // Follows `rule` (a function of routing::View): reads the snapshots it asks for, until it
  // names a server. Throws its refusal, or RequestError(kTimeout) when no server is found.
  template <class Rule>
  std::string Route(const Rule& rule, SteadyClock::time_point deadline) {
    routing::View view;
    view.domain = session.options().domain;
    view.only_server = session.options().server;
    for (int asked = 0;; ++asked) {
      if (asked > 3)
        throw std::logic_error(
            "routing: a rule asked for one snapshot twice");  // routing.h: at most once
      routing::Decision decision = rule(view);
      if (const auto* server = std::get_if<std::string>(&decision)) return *server;
      if (const auto* refusal = std::get_if<RequestError>(&decision)) throw *refusal;
      switch (std::get<routing::Need>(decision)) {
        case routing::Need::kFleet:
          view.fleet = FleetNow();
          break;
        case routing::Need::kServers:
          view.servers = session.SettledServers(deadline);
          break;
        case routing::Need::kLists:
          view.lists = ListEach(deadline);
          break;
      }
    }
  }

  // The catalogue, then this client's own spawns with their age.
  routing::Fleet FleetNow() {
    routing::Fleet fleet;
    fleet.catalogue = session.CatalogueNow();
    std::lock_guard<std::mutex> lock(spawns_mu);
    const auto now = SteadyClock::now();
    for (const auto& [id, s] : spawns) fleet.spawns[id] = {s.server, now - s.at};
    return fleet;
  }

  // Every server's LIST answer, servers by name. A server that dies while asked (it times out
  // and its lease lapsed meanwhile) is left out: its fleet left with it.
  routing::Lists ListEach(SteadyClock::time_point deadline) {
    routing::Lists out;
    for (const auto& [name, info] : session.SettledServers(deadline)) {
      try {
        out.emplace_back(name, session.Call(protocol::ListRequest{}, name, session.Deadline()).ids);
      } catch (const RequestError& e) {
        if (e.code() == ErrorCode::kTimeout && session.ServersNow().count(name) == 0) continue;
        throw;
      }
    }
    return out;
  }

  // A request about one instance (its id is the first member of every such request), to the
  // server that holds it.
  template <class R>
  protocol::Reply CallInstance(const R& request) {
    CheckId(request.id);
    const auto deadline = session.Deadline();
    const std::string target = Route(
        [&](const routing::View& v) { return routing::InstanceTarget(request.id, v); }, deadline);
    return session.Call(request, target, deadline);
  }
  // World control, to one server.
  protocol::Reply CallWorld(const protocol::Request& request, const std::string& server) {
    const auto deadline = session.Deadline();
    const std::string target =
        Route([&](const routing::View& v) { return routing::WorldTarget(server, v); }, deadline);
    return session.Call(request, target, deadline);
  }

  // The catalogue for an identity that may not send LIST (the observer role): once every server
  // on sleigh/servers has as many alive entries as its ServerInfo counts (or at the deadline),
  // by server, then id.
  std::vector<InstanceInfo> CatalogueReadOnly() {
    const auto deadline = session.Deadline();
    const routing::Servers servers = session.SettledServers(deadline);
    routing::Catalogue now;
    session.WaitUntil(
        [&] {
          now = session.CatalogueNow();
          std::map<std::string, uint32_t> held;
          for (const auto& [id, info] : now) ++held[info.server];
          for (const auto& [name, info] : servers)
            if (held[name] < info.instances) return false;
          return true;
        },
        deadline, kSamplePoll);
    std::vector<InstanceInfo> out;
    for (auto& [id, info] : now) out.push_back(std::move(info));
    std::stable_sort(out.begin(), out.end(), [](const InstanceInfo& a, const InstanceInfo& b) {
      return a.server < b.server;
    });
    return out;
  }

  struct Spawned {
    std::string server;  // the server that answered
    SteadyClock::time_point at;
  };

  Session session;
  Streams streams;
  std::mutex spawns_mu;                   // not the session's: a request may hold that for seconds
  std::map<std::string, Spawned> spawns;  // this client's spawns by id (spawns_mu)
};

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Client::~Client() = default;
int Client::domain() const { return impl_->session.options().domain; }
std::string Client::server() const {
  const auto& only = impl_->session.options().server;
  return only.empty() ? impl_->session.LastServer() : only;
}

void Client::SetRequestKey(const std::string& key) {
  if (key.empty() || key.size() > 63)
    throw RequestError(ErrorCode::kInvalidParameter, "key: must be 1 to 63 characters");
  impl_->session.SetNextKey(key);
}

std::string Client::Spawn(const SpawnOptions& o) {
  CheckSpawn(o);
  const auto deadline = impl_->session.Deadline();
  const std::string target = impl_->Route(
      [&](const routing::View& v) { return routing::SpawnTarget(o.server, v); }, deadline);
  const std::string id = impl_->session.Call(protocol::SpawnRequest{o}, target, deadline).id;
  std::lock_guard<std::mutex> lock(impl_->spawns_mu);
  impl_->spawns[id] = {target, SteadyClock::now()};
  return id;
}

void Client::Kill(const std::string& id) {
  impl_->CallInstance(protocol::KillRequest{id});
  std::lock_guard<std::mutex> lock(impl_->spawns_mu);
  impl_->spawns.erase(id);
}

void Client::Reset(const std::string& id, const models::ParamMap& init) {
  CheckValues("init", init);
  impl_->CallInstance(protocol::ResetRequest{id, init});
}

void Client::SetParams(const std::string& id, const models::ParamMap& params) {
  CheckValues("params", params);
  impl_->CallInstance(protocol::SetParamsRequest{id, params});
}

void Client::SetGoal(const std::string& id, const control::Goal& goal) {
  CheckGoal(goal);
  impl_->CallInstance(protocol::GoalRequest{id, goal});
}

void Client::SendGoal(const std::string& id, const control::Goal& goal) {
  CheckId(id);
  impl_->streams.SendGoal(protocol::GoalRequest{id, goal});
}

void Client::Torque(const std::string& id, double tau) {
  impl_->CallInstance(protocol::TorqueRequest{id, tau});
}

void Client::RegisterController(const std::string& id) {
  impl_->CallInstance(protocol::RegisterControllerRequest{id});
}

void Client::UnregisterController(const std::string& id) {
  impl_->CallInstance(protocol::UnregisterControllerRequest{id});
}

std::vector<std::string> Client::List() {
  Session& session = impl_->session;
  if (!session.CanRequest()) {  // an observer: the catalogue instead of LIST
    std::vector<std::string> ids;
    for (const auto& info : impl_->CatalogueReadOnly()) ids.push_back(info.id);
    return ids;
  }
  if (!session.options().server.empty())
    return session.Call(protocol::ListRequest{}, session.options().server, session.Deadline()).ids;
  std::vector<std::string> ids;
  for (const auto& [name, more] : impl_->ListEach(session.Deadline()))
    ids.insert(ids.end(), more.begin(), more.end());
  return ids;
}

void Client::Pause(const std::string& server) {
  impl_->CallWorld(protocol::PauseRequest{}, server);
}
void Client::Resume(const std::string& server) {
  impl_->CallWorld(protocol::ResumeRequest{}, server);
}

uint64_t Client::Step(uint64_t ticks, const std::string& server) {
  if (ticks > 0xffffffffu) throw RequestError(ErrorCode::kBadRequest, "step: too many ticks");
  return impl_->CallWorld(protocol::StepRequest{ticks}, server).tick;
}

void Client::SetRate(const RateOptions& rate, const std::string& server) {
  impl_->CallWorld(rate, server);
}

std::vector<InstanceInfo> Client::Catalogue() {
  Session& session = impl_->session;
  if (!session.CanRequest()) return impl_->CatalogueReadOnly();
  const std::vector<std::string> ids = List();
  routing::Catalogue now;
  std::vector<std::string> missing;
  const bool complete = session.WaitUntil(
      [&] {
        now = session.CatalogueNow();
        missing.clear();
        for (const auto& id : ids)
          if (now.count(id) == 0) missing.push_back(id);
        return missing.empty();
      },
      session.Deadline(), kSamplePoll);
  if (!complete) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw RequestError(ErrorCode::kTimeout, "sleigh/instances lacks " + list + " after " +
                                                Seconds(session.options().timeout));
  }
  std::vector<InstanceInfo> out;
  for (const auto& id : ids) {
    out.push_back(now[id]);
    now.erase(id);
  }
  for (auto& [id, info] : now) out.push_back(std::move(info));
  return out;
}

std::optional<InstanceInfo> Client::Info(const std::string& id, milliseconds wait) {
  std::optional<InstanceInfo> found;
  impl_->session.WaitUntil(
      [&] {
        auto now = impl_->session.CatalogueNow();
        if (const auto it = now.find(id); it != now.end()) found = std::move(it->second);
        return found.has_value();
      },
      SteadyClock::now() + wait, kSamplePoll);
  return found;
}

std::vector<InstanceInfo> Client::CatalogueNow() {
  std::vector<InstanceInfo> out;
  for (auto& [id, info] : impl_->session.CatalogueNow()) out.push_back(std::move(info));
  return out;
}

template <class T>
std::unique_ptr<Stream<T>> Client::Subscribe(int depth) {
  return impl_->streams.Subscribe<T>(depth);
}
// Subscribe<T> for every type of protocol::Streams, instantiated and emitted here where it is
// defined (an object with external linkage holds their addresses): a new stream type needs
// nothing in this file (streams.cc emits Streams::Subscribe<T> the same way).
template <class... T>
constexpr auto SubscribeEach(std::tuple<T...>*) {
  return std::make_tuple(&Client::Subscribe<T>...);
}
extern const auto kSubscribeEach = SubscribeEach(static_cast<protocol::Streams*>(nullptr));

std::unique_ptr<StateStream> Client::SubscribeState(const std::string& id, int depth) {
  return impl_->streams.Subscribe<State>(depth, id);
}
std::unique_ptr<EventStream> Client::SubscribeEvents() { return Subscribe<Event>(); }
std::unique_ptr<ClockStream> Client::SubscribeClock(int depth) { return Subscribe<Clock>(depth); }
std::unique_ptr<ControllerStream> Client::SubscribeControllerStatus(const std::string& id) {
  return impl_->streams.Subscribe<ControllerReport>(1, id);
}

std::optional<ServerInfo> Client::Server(milliseconds wait) {
  std::optional<ServerInfo> found;
  impl_->session.WaitUntil(
      [&] {
        const std::string want = server();
        auto servers = impl_->session.ServersNow();
        if (!want.empty()) {
          if (const auto it = servers.find(want); it != servers.end())
            found = std::move(it->second);
        } else if (!servers.empty()) {
          found = std::move(servers.begin()->second);
        }
        return found.has_value();
      },
      SteadyClock::now() + wait, kSamplePoll);
  return found;
}

std::vector<ServerInfo> Client::Servers(milliseconds wait) {
  const std::string& only = impl_->session.options().server;
  std::vector<ServerInfo> out;
  impl_->session.WaitUntil(
      [&] {
        out.clear();
        for (auto& [name, info] : impl_->session.ServersNow())
          if (only.empty() || name == only) out.push_back(std::move(info));
        return !out.empty();
      },
      SteadyClock::now() + wait, kSamplePoll);
  return out;
}

std::unique_ptr<TorqueWriter> Client::MakeTorqueWriter(const std::string& id, double lease_s) {
  CheckId(id);
  if (!(lease_s > 0.0 && lease_s < 3600.0))
    throw RequestError(ErrorCode::kInvalidParameter, "lease: must be in (0, 3600) s");
  return impl_->streams.MakeTorqueWriter(id, lease_s);
}

}  // namespace sleigh::client
