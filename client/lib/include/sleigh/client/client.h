// libsleigh_client: a C++ API to sleighd that hides DDS and the generated types.
//
//   sleigh::client::Client c;                        // domain 0, 3 s timeout
//   sleigh::client::SpawnOptions spawn;
//   spawn.model = "viscous";
//   std::string id = c.Spawn(spawn);
//   auto states = c.SubscribeState(id);
//   if (auto s = states->Next(std::chrono::seconds(1))) use(s->x);
//   auto torque = c.MakeTorqueWriter(id);     // liveliness lease 0.5 s
//   torque->Send(0.2);
//
// Requests (Spawn ... SetRate) block until the server replies or the client's timeout passes,
// and throw RequestError with the server's typed error code (or kTimeout). The first request
// to a server also waits for it to be discovered (within the same timeout). A spawn, goal or
// set request whose goal needs a plan is answered when the plan is done (a shooting speed plan:
// up to about a second).
//
// Several servers, one fleet. Every sleighd on the domain announces itself on sleigh/servers
// (Servers()); ids are unique across them. With ClientOptions::server empty, the client talks to
// all of them, each request addressed to one by name (the others ignore it):
//   - Kill, Reset, SetParams, SetGoal, Torque go to the server that holds the instance: the
//     catalogue's InstanceInfo::server (else the server that answered this client's spawn of
//     it; else, with one server, that one; else the server whose LIST holds it; else
//     UNKNOWN_INSTANCE).
//   - Spawn goes to SpawnOptions::server, else to the least loaded server (placement.h: fewest
//     instances relative to capacity, instances counted from the catalogue and at least
//     ServerInfo's count; then load; then name). A spawn with an id that lives on another server
//     is refused with DUPLICATE_ID.
//   - List, Catalogue and CatalogueNow cover every server (List: each server's ids in its own
//     order, servers by name).
//   - Pause, Resume, Step, SetRate go to the server named in the call; with none named and
//     exactly one server on the domain, to that one; with several, BAD_REQUEST (nothing sent):
//     each server keeps its own time, so there is no world-wide pause.
// With ClientOptions::server set, every request goes to that server only and List, Catalogue
// and Servers show only its instances.
// A server that dies leaves the catalogue and sleigh/servers one catalogue lease
// (wire::kCatalogueLease, 2 s) after its last liveliness assertion.
//
// Torque writers (MakeTorqueWriter) have MANUAL_BY_TOPIC liveliness with a lease: every Send
// asserts it. A writer that neither sends nor calls AssertAlive for one lease (because its
// process hangs or dies) is "not alive"; the server then zeroes that instance's torque and
// publishes EV_TORQUE_WRITER_LOST. Destroying the writer has the same effect at once. Keep the
// lease a few ticks longer than your command period; a torque request (Torque()) is held until
// changed and has no lease (only the instance's command timeout, if set, applies).
//
// Streams deliver in arrival order; Next(timeout) returns nullopt on timeout. A State stream
// keeps `depth` samples per instance (1: only the newest if you fall behind).
// Thread safety: a Client may be used from several threads; a stream or writer from one.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sleigh/client/types.h"

namespace sleigh::client {

struct ClientOptions {
  int domain = 0;
  // Talk to this server only, by name. Empty: every server on the domain (see above).
  std::string server;
  std::chrono::milliseconds timeout{3000};  // per request (and for discovery of the server)
  std::string dds_config;                   // empty: CYCLONEDDS_URI, else built-in loopback-only
  // DDS Security identity directory (security/README.md); empty: off. With it, the calls the
  // identity's role does not permit throw RequestError(kBadRequest) naming the topic (a torque
  // or goal writer: std::runtime_error); an observer's List and Catalogue read the catalogue
  // (sleigh/instances) instead of asking the servers.
  std::string security_dir;
};

template <class T>
class Stream {
 public:
  struct Source {
    virtual ~Source() = default;
    virtual std::optional<T> Next(std::chrono::milliseconds timeout) = 0;
  };
  explicit Stream(std::unique_ptr<Source> source) : source_(std::move(source)) {}
  std::optional<T> Next(std::chrono::milliseconds timeout) { return source_->Next(timeout); }

 private:
  std::unique_ptr<Source> source_;
};
using StateStream = Stream<State>;
using EventStream = Stream<Event>;
using ClockStream = Stream<Clock>;
using ControllerStream = Stream<ControllerReport>;

// Calls f for every sample of a stream, on its own thread, until destroyed (which takes at
// most 100 ms).
class Subscription {
 public:
  template <class T>
  Subscription(std::unique_ptr<Stream<T>> stream, std::function<void(const T&)> f)
      : thread_([this, s = std::shared_ptr<Stream<T>>(std::move(stream)), f = std::move(f)] {
          while (!stop_)
            if (auto v = s->Next(std::chrono::milliseconds(100))) f(*v);
        }) {}
  ~Subscription() {
    stop_ = true;
    thread_.join();
  }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class TorqueWriter {
 public:
  struct Impl;
  explicit TorqueWriter(std::unique_ptr<Impl> impl);
  ~TorqueWriter();  // the server sees the writer gone: zero torque
  // tau [N m] for the instance; `answers` = State::seq it responds to. Throws std::runtime_error
  // when DDS refuses the write (the server validates the value and reports on sleigh/events).
  void Send(double tau, uint64_t answers = 0);
  // Liveliness without a new command (e.g. while the world is paused).
  void AssertAlive();
  const std::string& id() const;
  double lease() const;  // [s]

 private:
  std::unique_ptr<Impl> impl_;
};

// The checks a request makes before anything is sent: ids of at most 63 characters, model and
// parameter names of 31, at most 32 parameters or initial-state entries, at most 1000 waypoints
// (the IDL bounds; longer values are refused, never cut). Each throws RequestError
// (kInvalidParameter; kInvalidGoal for the waypoints), so a program can check its arguments
// before it creates a Client (sleighctl does: bad arguments exit 2 before DDS starts).
void CheckId(const std::string& id);
void CheckValues(const std::string& field,
                 const models::ParamMap& values);  // field: "params", "init"
void CheckGoal(const control::Goal& goal);
void CheckSpawn(const SpawnOptions& options);

class Client {
 public:
  // Joins the DDS domain; throws std::runtime_error when DDS cannot start.
  explicit Client(ClientOptions options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // Requests. Each throws RequestError.
  //
  // Idempotency: the next request other than List (one only) carries `key` (1..63 characters,
  // chosen by the caller, e.g. a UUID; throws RequestError(kInvalidParameter) otherwise). A
  // server that already answered that key answers the same again without executing anything, and
  // one still executing it answers both when done: after a TIMEOUT, the same call under the same
  // key is safe (a spawn is not made twice, a step not stepped twice). A key names one request: a
  // different op under it is BAD_REQUEST. Servers remember the last 4096 keys, not across restarts.
  void SetRequestKey(const std::string& key);
  std::string Spawn(const SpawnOptions& options);  // the new instance's id
  void Kill(const std::string& id);
  void Reset(const std::string& id, const models::ParamMap& init = {});
  void SetParams(const std::string& id, const models::ParamMap& params);
  void SetGoal(const std::string& id, const control::Goal& goal);
  // The same on the sleigh/goal topic, without a reply: a rejected goal shows only as an
  // EV_COMMAND_REJECTED event (for streaming goals, e.g. a moving heading reference).
  void SendGoal(const std::string& id, const control::Goal& goal);
  void Torque(const std::string& id, double tau);  // held until changed (zero-order hold)
  std::vector<std::string> List();                 // ids of every server (see above)
  // World control of one server: `server`, else ClientOptions::server, else the only one.
  void Pause(const std::string& server = "");
  void Resume(const std::string& server = "");
  // Paused, lockstep or synchronous world; returns the tick reached. In lockstep every tick also
  // waits for the registered controllers: set ClientOptions::timeout for the whole step.
  uint64_t Step(uint64_t ticks, const std::string& server = "");
  // mode kLockstep / kSynchronous: see "Lockstep" below.
  void SetRate(const RateOptions& rate, const std::string& server = "");

  // Lockstep. In TimeMode kLockstep and kSynchronous every tick waits until each registered
  // controller has answered the last published state of its instance: a TorqueWriter::Send with
  // answers = that State::seq (a rejected value counts as the answer). Register after creating
  // the instance's TorqueWriter: a controller that dies is dropped after that writer's lease
  // (EV_CONTROLLER_DROPPED), one that never answers after the server's lockstep_timeout. While
  // waiting for a state, call AssertAlive every fraction of the lease: in a barrier the wait can
  // be as long as the slowest controller. The server publishes an unanswered state again every
  // 0.1 s (a best-effort sample can be lost); answer it again, with the same torque. The request
  // goes to the server that holds the instance.
  void RegisterController(const std::string& id);
  void UnregisterController(const std::string& id);

  // The catalogue as sleigh/instances shows it (transient-local: what any late joiner sees):
  // waits until it holds every id of List(), then returns every alive entry, List() order
  // first. Throws RequestError(kTimeout) when entries are missing after the timeout.
  std::vector<InstanceInfo> Catalogue();
  // One entry, waiting up to `wait` for it to arrive.
  std::optional<InstanceInfo> Info(const std::string& id, std::chrono::milliseconds wait);
  // The alive entries sleigh/instances holds right now, in id order, without asking the server:
  // a killed instance is gone from it as soon as its dispose arrives.
  std::vector<InstanceInfo> CatalogueNow();

  // Every sample of T's topic, for any type of protocol::Streams (State, InstanceInfo, Event,
  // Clock, ControllerReport, ServerInfo); `depth` samples kept per instance for a slow reader
  // (<= 1: the topic's own history, 64 for events).
  template <class T>
  std::unique_ptr<Stream<T>> Subscribe(int depth = 1);

  // Streams: id empty = every instance.
  std::unique_ptr<StateStream> SubscribeState(const std::string& id = "", int depth = 1);
  std::unique_ptr<EventStream> SubscribeEvents();  // with the last 64 events as history
  std::unique_ptr<ClockStream> SubscribeClock(
      int depth = 1);  // depth: ticks kept for a slow reader
  std::unique_ptr<ControllerStream> SubscribeControllerStatus(const std::string& id = "");
  // The newest ServerInfo of server() (the first alive server by name while server() is empty),
  // waiting up to `wait` for it.
  std::optional<ServerInfo> Server(std::chrono::milliseconds wait);
  // Every alive server (only ClientOptions::server's, when set), by name; waits up to `wait`
  // for at least one.
  std::vector<ServerInfo> Servers(std::chrono::milliseconds wait);

  // Waits until the server's torque reader has matched (throws RequestError(kTimeout)).
  std::unique_ptr<TorqueWriter> MakeTorqueWriter(const std::string& id, double lease_s = 0.5);

  int domain() const;
  // ClientOptions::server, else the server this client's latest request went to; empty before.
  std::string server() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sleigh::client
