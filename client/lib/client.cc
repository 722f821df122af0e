#include "sleigh/client/client.h"

#include <dds/dds.h>

#include <algorithm>
#include <limits>
#include <array>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <tuple>
#include <type_traits>

#include "sleigh/client/placement.h"
#include "sleigh/wire/loan.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"
#include "sleigh/wire/translate.h"

namespace sleigh::client {
namespace {

using Clock_ = std::chrono::steady_clock;
using std::chrono::milliseconds;
using wire::Endpoint;
using wire::Topic;

dds_duration_t Nanos(Clock_::duration d) {
  return std::max<dds_duration_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
}

using wire::MakeTopic;

dds_entity_t MakeReader(dds_entity_t pp, dds_entity_t topic, Topic t, int depth = 0) {
  auto qos = wire::MakeQos(t, Endpoint::kReader);
  if (depth > 1) dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  const dds_entity_t r = dds_create_reader(pp, topic, qos.get(), nullptr);
  if (r < 0) throw std::runtime_error(std::string("cannot create reader for ") + wire::TopicName(t) + ": " + wire::DdsError(r));
  return r;
}

using wire::Loan;

// How many readers a writer matches / writers a reader matches now. Throws std::runtime_error
// when DDS cannot tell (the status would otherwise be read uninitialised).
uint32_t MatchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  const dds_return_t rc = dds_get_publication_matched_status(writer, &st);
  if (rc != DDS_RETCODE_OK) throw std::runtime_error("cannot read a writer's matched status: " + wire::DdsError(rc));
  return st.current_count;
}
uint32_t MatchedWriters(dds_entity_t reader) {
  dds_subscription_matched_status_t st{};
  const dds_return_t rc = dds_get_subscription_matched_status(reader, &st);
  if (rc != DDS_RETCODE_OK) throw std::runtime_error("cannot read a reader's matched status: " + wire::DdsError(rc));
  return st.current_count;
}

// Checks that a string fits its IDL bound, so that nothing is cut silently.
void Fits(const std::string& field, const std::string& text, size_t bound) {
  if (text.size() > bound)
    throw RequestError(ErrorCode::kInvalidParameter, field + ": longer than " + std::to_string(bound) + " characters");
}
// The goal on the wire; throws RequestError(kInvalidGoal) for more waypoints than the bound.
void GoalToWire(const control::Goal& goal, wire::WireGoal* out) {
  try {
    wire::ToWire(goal, out);
  } catch (const std::invalid_argument& e) {
    throw RequestError(ErrorCode::kInvalidGoal, e.what());
  }
}

// A stream over one reader: a waitset with a read condition; `convert` returns nullopt to skip
// a sample (invalid data, another instance).
template <class T, class Sample>
class DdsSource final : public Stream<T>::Source {
 public:
  using Convert = std::function<std::optional<T>(const Sample&, const dds_sample_info_t&)>;
  DdsSource(dds_entity_t pp, dds_entity_t reader, Convert convert) : reader_(reader), convert_(std::move(convert)) {
    waitset_ = dds_create_waitset(pp);
    const dds_entity_t cond = dds_create_readcondition(reader_, DDS_ANY_STATE);
    if (waitset_ < 0 || cond < 0 || dds_waitset_attach(waitset_, cond, 0) < 0)
      throw std::runtime_error("cannot create a waitset for a stream");
  }
  ~DdsSource() override {
    dds_delete(waitset_);
    dds_delete(reader_);
  }
  std::optional<T> Next(milliseconds timeout) override {
    const auto deadline = Clock_::now() + timeout;
    for (;;) {
      if (!queue_.empty()) {
        T v = std::move(queue_.front());
        queue_.pop_front();
        return v;
      }
      Take();
      if (!queue_.empty()) continue;
      const auto left = deadline - Clock_::now();
      if (left <= Clock_::duration::zero()) return std::nullopt;
      dds_waitset_wait(waitset_, nullptr, 0, Nanos(left));
    }
  }

 private:
  void Take() {
    constexpr int kBatch = 256;
    void* buf[kBatch] = {nullptr};
    dds_sample_info_t info[kBatch];
    const int n = dds_take(reader_, buf, info, kBatch, kBatch);
    const Loan loan(reader_, buf, n);
    for (int i = 0; i < n; ++i)
      if (auto v = convert_(*static_cast<const Sample*>(buf[i]), info[i])) queue_.push_back(std::move(*v));
  }

  dds_entity_t reader_;
  dds_entity_t waitset_ = 0;
  Convert convert_;
  std::deque<T> queue_;
};

// The IDL type of a protocol type's topic.
template <class T>
using SampleOf = decltype(wire::WireBuffer<T>::sample);

// Data samples only; with `id` (types keyed by instance id), of that instance only.
template <class T>
typename DdsSource<T, SampleOf<T>>::Convert DataOf(const std::string& id) {
  return [id](const SampleOf<T>& s, const dds_sample_info_t& info) -> std::optional<T> {
    if (!info.valid_data) return std::nullopt;
    if constexpr (std::is_same_v<T, State> || std::is_same_v<T, ControllerReport>)
      if (!id.empty() && id != s.id) return std::nullopt;
    return wire::FromWire(s);
  };
}

}  // namespace

void CheckId(const std::string& id) { Fits("id", id, 63); }

void CheckValues(const std::string& field, const models::ParamMap& values) {
  if (values.size() > 32) throw RequestError(ErrorCode::kInvalidParameter, field + ": at most 32 entries");
  for (const auto& [name, value] : values) Fits(field + "." + name, name, 31);
}

void CheckGoal(const control::Goal& goal) {
  wire::WireGoal w;
  GoalToWire(goal, &w);
}

void CheckSpawn(const SpawnOptions& o) {
  CheckId(o.id);
  Fits("model", o.model, 31);
  Fits("server", o.server, 31);
  CheckValues("params", o.params);
  CheckValues("init", o.init);
  CheckGoal(o.goal);
}

struct TorqueWriter::Impl {
  dds_entity_t writer = 0;
  std::string id;
  double lease = 0.0;
  uint64_t seq = 0;
};

TorqueWriter::TorqueWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TorqueWriter::~TorqueWriter() { dds_delete(impl_->writer); }

void TorqueWriter::Send(double tau, uint64_t answers) {
  const sleigh_TorqueCommand c = wire::ToWire(protocol::TorqueSample{impl_->id, tau, ++impl_->seq, answers});
  const dds_return_t rc = dds_write(impl_->writer, &c);
  if (rc != DDS_RETCODE_OK) throw std::runtime_error("torque write failed: " + wire::DdsError(rc));
  dds_write_flush(impl_->writer);  // in case the process turned write batching on
}

void TorqueWriter::AssertAlive() { dds_assert_liveliness(impl_->writer); }
const std::string& TorqueWriter::id() const { return impl_->id; }
double TorqueWriter::lease() const { return impl_->lease; }

// Several servers, one fleet. Every request is addressed to one server by name: instance
// requests to the server that holds the instance (the catalogue's InstanceInfo.server, else the
// server that answered this client's spawn of it), a spawn to the named or the least loaded
// server (placement.h), world control to the named or the only one, List to every server.
// With ClientOptions::server set, all of them go to that server only.
struct Client::Impl {
  explicit Impl(ClientOptions o)
      : options(std::move(o)), participant(options.domain, options.dds_config), born(Clock_::now()) {
    const dds_entity_t pp = participant.handle();
    request_topic = MakeTopic(pp, Topic::kRequest, &sleigh_Request_desc);
    reply_topic = MakeTopic(pp, Topic::kReply, &sleigh_Reply_desc);
    torque_topic = MakeTopic(pp, Topic::kTorque, &sleigh_TorqueCommand_desc);
    goal_topic = MakeTopic(pp, Topic::kGoal, &sleigh_Goal_desc);

    auto wqos = wire::MakeQos(Topic::kRequest, Endpoint::kWriter);
    request_writer = dds_create_writer(pp, request_topic, wqos.get(), nullptr);
    if (request_writer < 0) throw std::runtime_error("cannot create the request writer: " + wire::DdsError(request_writer));
    dds_guid_t g;
    if (dds_get_guid(request_writer, &g) != DDS_RETCODE_OK) throw std::runtime_error("cannot read the writer GUID");
    std::copy(std::begin(g.v), std::end(g.v), guid.begin());
    reply_reader = MakeReader(pp, reply_topic, Topic::kReply);
    reply_waitset = dds_create_waitset(pp);
    const dds_entity_t cond = dds_create_readcondition(reply_reader, DDS_ANY_STATE);
    if (reply_waitset < 0 || cond < 0 || dds_waitset_attach(reply_waitset, cond, 0) < 0)
      throw std::runtime_error("cannot create the reply waitset");
    // Transient-local readers made now, so the fleet and the servers are known by first use.
    catalogue_reader = MakeReader(pp, TopicHandle<InstanceInfo>(), Topic::kInstances);
    servers_reader = MakeReader(pp, TopicHandle<ServerInfo>(), Topic::kServers);
  }

  Clock_::time_point Deadline() const { return Clock_::now() + options.timeout; }

  // The topic entity of a published type, made on first use.
  template <class T>
  dds_entity_t TopicHandle() {
    constexpr int i = static_cast<int>(wire::TopicOf<T>::kTopic);
    std::lock_guard<std::mutex> lock(topics_mu);
    if (topics[i] == 0) topics[i] = MakeTopic(participant.handle(), wire::TopicOf<T>::kTopic, wire::TopicOf<T>::Descriptor());
    return topics[i];
  }

  // A stream of T's topic, keeping `depth` samples per instance (<= 1: the topic's own history).
  template <class T>
  std::unique_ptr<Stream<T>> Subscribe(int depth, typename DdsSource<T, SampleOf<T>>::Convert convert) {
    const dds_entity_t pp = participant.handle();
    const dds_entity_t r = MakeReader(pp, TopicHandle<T>(), wire::TopicOf<T>::kTopic, depth);
    return std::make_unique<Stream<T>>(std::make_unique<DdsSource<T, SampleOf<T>>>(pp, r, std::move(convert)));
  }

  // Sends one request to the server `target` and waits for its reply. Throws RequestError.
  protocol::Reply Call(const protocol::Request& request, const std::string& target, Clock_::time_point deadline) {
    wire::RequestBuffer body;
    try {
      wire::ToWire(request, &body);
    } catch (const std::invalid_argument& e) {  // the client checks bounds before; this is the last guard
      throw RequestError(ErrorCode::kBadRequest, e.what());
    }
    std::lock_guard<std::mutex> lock(mu);
    if (connected.count(target) == 0) Connect(target, deadline);
    const uint64_t s = Send(body.body, target);
    {
      std::lock_guard<std::mutex> names(state_mu);
      last_server = target;
    }
    if (auto r = Await(s, target, deadline)) return *r;
    connected.erase(target);  // the server may have been replaced: handshake again next time
    throw RequestError(ErrorCode::kTimeout, "no reply from sleighd '" + target + "' within " + Seconds(options.timeout) +
                                                " (DDS domain " + std::to_string(options.domain) + ")");
  }

  uint64_t Send(const sleigh_RequestBody& body, const std::string& target) {
    sleigh_Request r{};
    std::copy(guid.begin(), guid.end(), std::begin(r.client));
    r.seq = ++seq;
    wire::CopyBounded(r.server, target);  // the other servers ignore it
    r.body = body;
    const dds_return_t rc = dds_write(request_writer, &r);
    if (rc != DDS_RETCODE_OK) throw RequestError(ErrorCode::kInternal, "request write failed: " + wire::DdsError(rc));
    dds_write_flush(request_writer);  // in case the process turned write batching on
    return r.seq;
  }

  // The reply of `target` to `want`, or nullopt at the deadline. Replies to other clients, of
  // other servers and stale ones are dropped. Throws RequestError for an error reply.
  std::optional<protocol::Reply> Await(uint64_t want, const std::string& target, Clock_::time_point deadline) {
    for (;;) {
      std::optional<protocol::Reply> result;
      std::optional<RequestError> error;
      void* buf[16] = {nullptr};
      dds_sample_info_t info[16];
      int n;
      while ((n = dds_take(reply_reader, buf, info, 16, 16)) > 0) {
        const Loan loan(reply_reader, buf, n);
        for (int i = 0; i < n; ++i) {
          const auto& r = *static_cast<const sleigh_Reply*>(buf[i]);
          if (!info[i].valid_data || r.seq != want || !std::equal(guid.begin(), guid.end(), std::begin(r.client)))
            continue;
          if (target != r.server || result || error) continue;
          protocol::Reply reply = wire::FromWire(r);
          if (!reply.ok()) error.emplace(reply.code, reply.message);
          else result = std::move(reply);
        }
      }
      if (error) throw *error;
      if (result) return result;
      const auto left = deadline - Clock_::now();
      if (left <= Clock_::duration::zero()) return std::nullopt;
      dds_waitset_wait(reply_waitset, nullptr, 0, Nanos(left));
    }
  }

  // Waits until some server's request reader and reply writer are matched, then until `target`
  // has answered one idempotent LIST: only then is our reply reader known to its reply writer (a
  // reply written before that would be lost, the topics are volatile).
  void Connect(const std::string& target, Clock_::time_point deadline) {
    for (;;) {
      if (MatchedReaders(request_writer) > 0 && MatchedWriters(reply_reader) > 0) break;
      if (Clock_::now() >= deadline)
        throw RequestError(ErrorCode::kTimeout, "no sleighd found on DDS domain " + std::to_string(options.domain) +
                                                    " within " + Seconds(options.timeout));
      std::this_thread::sleep_for(milliseconds(5));
    }
    wire::RequestBuffer ping;
    wire::ToWire(protocol::ListRequest{}, &ping);
    for (;;) {
      const uint64_t s = Send(ping.body, target);
      const auto retry = std::min(deadline, Clock_::now() + milliseconds(200));
      if (Await(s, target, retry)) break;
      if (Clock_::now() >= deadline)
        throw RequestError(ErrorCode::kTimeout, "sleighd '" + target + "' on DDS domain " +
                                                    std::to_string(options.domain) + " did not answer within " +
                                                    Seconds(options.timeout));
    }
    connected.insert(target);
  }

  static std::string Seconds(milliseconds d) { return models::FormatValue(static_cast<double>(d.count()) / 1000.0) + " s"; }

  // The servers alive on sleigh/servers now, by name (a server that died leaves one catalogue
  // lease after its last liveliness assertion).
  std::map<std::string, ServerInfo> ServersNow() {
    std::map<std::string, ServerInfo> out;
    void* buf[64] = {nullptr};
    dds_sample_info_t info[64];
    const uint32_t mask = DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE;
    const int n = dds_read_mask(servers_reader, buf, info, 64, 64, mask);
    const Loan loan(servers_reader, buf, n);
    for (int i = 0; i < n; ++i)
      if (info[i].valid_data) {
        ServerInfo s = wire::FromWire(*static_cast<const sleigh_ServerInfo*>(buf[i]));
        out[s.name] = std::move(s);
      }
    return out;
  }

  // Alive ServerInfo writers matched by our reader: one per running server.
  uint32_t AliveServerWriters() {
    dds_liveliness_changed_status_t st{};
    if (dds_get_liveliness_changed_status(servers_reader, &st) != DDS_RETCODE_OK) return 0;
    return static_cast<uint32_t>(st.alive_count);
  }

  // The servers, for a choice among them (placement, world control, an unknown id): at least one,
  // and a settled view: every alive ServerInfo writer has delivered its sample, and the client
  // has been on the domain for kDiscoverySettle (a process that has just started may not have
  // discovered every server yet; on loopback all of them answer its first discovery message
  // within tens of milliseconds). Waits until `deadline`; throws RequestError(kTimeout) only
  // when no server was seen at all.
  std::map<std::string, ServerInfo> AwaitServers(Clock_::time_point deadline) {
    for (;;) {
      auto servers = ServersNow();
      const bool settled = Clock_::now() - born >= kDiscoverySettle && servers.size() >= AliveServerWriters();
      if (!servers.empty() && (settled || Clock_::now() >= deadline)) return servers;
      if (Clock_::now() >= deadline)
        throw RequestError(ErrorCode::kTimeout, "no sleighd found on DDS domain " + std::to_string(options.domain) +
                                                    " within " + Seconds(options.timeout));
      std::this_thread::sleep_for(milliseconds(10));
    }
  }

  static std::string Names(const std::map<std::string, ServerInfo>& servers) {
    std::string s;
    for (const auto& [name, info] : servers) s += (s.empty() ? "" : ", ") + name;
    return s;
  }

  // Alive catalogue entries currently held by the reader: every server's, or only those of
  // options.server when it is set.
  std::map<std::string, InstanceInfo> CatalogueNow() {
    std::map<std::string, InstanceInfo> out;
    std::vector<void*> buf(16384, nullptr);
    std::vector<dds_sample_info_t> info(buf.size());
    const uint32_t mask = DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE;
    const int n = dds_read_mask(catalogue_reader, buf.data(), info.data(), buf.size(), static_cast<uint32_t>(buf.size()), mask);
    const Loan loan(catalogue_reader, buf.data(), n);
    for (int i = 0; i < n; ++i)
      if (info[i].valid_data) {
        InstanceInfo entry = wire::FromWire(*static_cast<const sleigh_InstanceInfo*>(buf[i]));
        if (options.server.empty() || entry.server == options.server) out[entry.id] = std::move(entry);
      }
    return out;
  }

  // World control goes to the named server, else options.server, else the only server there is.
  std::string WorldTarget(const std::string& named, Clock_::time_point deadline) {
    if (!named.empty()) return named;
    if (!options.server.empty()) return options.server;
    const auto servers = AwaitServers(deadline);
    if (servers.size() == 1) return servers.begin()->first;
    throw RequestError(ErrorCode::kBadRequest, "world control needs a server name: " + std::to_string(servers.size()) +
                                                   " servers on DDS domain " + std::to_string(options.domain) + " (" +
                                                   Names(servers) + ")");
  }

  // Every server's LIST answer, servers by name. A server that dies while asked (it times out
  // and its lease lapsed meanwhile) is left out: its fleet left with it.
  std::vector<std::pair<std::string, std::vector<std::string>>> ListEach(Clock_::time_point deadline) {
    std::vector<std::pair<std::string, std::vector<std::string>>> out;
    for (const auto& [name, info] : AwaitServers(deadline)) {
      try {
        out.emplace_back(name, Call(protocol::ListRequest{}, name, Deadline()).ids);
      } catch (const RequestError& e) {
        if (e.code() == ErrorCode::kTimeout && ServersNow().count(name) == 0) continue;
        throw;
      }
    }
    return out;
  }

  // The server that holds `id`: the catalogue's entry, else the server that answered our spawn
  // of it, else the only server there is, else the server whose LIST has it (a process that has
  // just started may not hold every server's catalogue yet: transient-local history arrives
  // after discovery).
  std::string InstanceTarget(const std::string& id, Clock_::time_point deadline) {
    if (!options.server.empty()) return options.server;
    const auto catalogue = CatalogueNow();
    if (const auto it = catalogue.find(id); it != catalogue.end()) return it->second.server;
    {
      std::lock_guard<std::mutex> lock(state_mu);
      if (const auto it = spawned.find(id); it != spawned.end()) return it->second.server;
    }
    const auto servers = AwaitServers(deadline);
    if (servers.size() == 1) return servers.begin()->first;
    for (const auto& [name, ids] : ListEach(deadline))
      if (std::find(ids.begin(), ids.end(), id) != ids.end()) return name;
    throw RequestError(ErrorCode::kUnknownInstance, "id: no instance '" + id + "' on any of the " +
                                                        std::to_string(servers.size()) + " servers (" + Names(servers) + ")");
  }

  // A request about one instance (its id is the first member of every such request), to the
  // server that holds it.
  template <class R>
  protocol::Reply CallInstance(const R& request) {
    CheckId(request.id);
    const auto deadline = Deadline();
    return Call(request, InstanceTarget(request.id, deadline), deadline);
  }
  // World control, to one server.
  protocol::Reply CallWorld(const protocol::Request& request, const std::string& server) {
    const auto deadline = Deadline();
    return Call(request, WorldTarget(server, deadline), deadline);
  }

  // A spawn goes to the named server, else options.server, else the least loaded one: the
  // instances are counted from the catalogue (which every spawn updates at once; ServerInfo
  // comes once a second) plus this client's spawns whose entry has not arrived yet, and at
  // least ServerInfo's count.
  std::string SpawnTarget(const std::string& named, Clock_::time_point deadline) {
    if (!named.empty()) {
      if (!options.server.empty() && named != options.server)
        throw RequestError(ErrorCode::kBadRequest, "server: this client talks to '" + options.server +
                                                       "' only, not to '" + named + "'");
      return named;
    }
    if (!options.server.empty()) return options.server;
    const auto servers = AwaitServers(deadline);
    const auto catalogue = CatalogueNow();
    std::map<std::string, uint64_t> count;
    for (const auto& [id, info] : catalogue) ++count[info.server];
    {
      std::lock_guard<std::mutex> lock(state_mu);
      const auto now = Clock_::now();
      for (const auto& [id, s] : spawned)
        if (catalogue.count(id) == 0 && now - s.at < kUnseenSpawn) ++count[s.server];
    }
    std::vector<ServerLoad> loads;
    // Both counts can only be behind the truth (the catalogue of a process that has just started
    // may still be arriving; ServerInfo is up to a second old): take the larger.
    for (const auto& [name, info] : servers)
      loads.push_back({name, std::max<uint64_t>(count[name], info.instances), info.capacity, info.load});
    return *PickServer(loads);
  }

  // A spawn this client made counts for its server until its catalogue entry is in, at most this
  // long (an instance killed before its entry ever came must not count forever).
  static constexpr auto kUnseenSpawn = std::chrono::seconds(2);
  static constexpr auto kDiscoverySettle = std::chrono::milliseconds(300);
  struct Spawned {
    std::string server;
    Clock_::time_point at;
  };

  ClientOptions options;
  wire::Participant participant;
  const Clock_::time_point born;  // when this client joined the domain
  dds_entity_t request_topic = 0, reply_topic = 0, torque_topic = 0, goal_topic = 0;
  std::mutex topics_mu;
  dds_entity_t topics[wire::kTopicCount] = {};  // of the published types, by Topic (topics_mu)
  dds_entity_t goal_writer = 0;  // made on first SendGoal
  dds_entity_t request_writer = 0, reply_reader = 0, reply_waitset = 0, catalogue_reader = 0, servers_reader = 0;
  std::array<uint8_t, 16> guid{};
  std::mutex mu;  // one request at a time: seq, connected
  uint64_t seq = 0;
  std::set<std::string> connected;  // servers that answered our handshake
  std::mutex state_mu;              // not mu: a request may hold that for seconds
  std::string last_server;          // the server of the latest request (state_mu)
  std::map<std::string, Spawned> spawned;  // id -> server that answered our spawn (state_mu)
};

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Client::~Client() = default;
int Client::domain() const { return impl_->options.domain; }
std::string Client::server() const {
  if (!impl_->options.server.empty()) return impl_->options.server;
  std::lock_guard<std::mutex> lock(impl_->state_mu);
  return impl_->last_server;
}

std::string Client::Spawn(const SpawnOptions& o) {
  CheckSpawn(o);
  const auto deadline = impl_->Deadline();
  const std::string target = impl_->SpawnTarget(o.server, deadline);
  const std::string id = impl_->Call(protocol::SpawnRequest{o}, target, deadline).id;
  std::lock_guard<std::mutex> lock(impl_->state_mu);
  impl_->spawned[id] = {target, Clock_::now()};
  return id;
}

void Client::Kill(const std::string& id) {
  impl_->CallInstance(protocol::KillRequest{id});
  std::lock_guard<std::mutex> lock(impl_->state_mu);
  impl_->spawned.erase(id);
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
  wire::GoalBuffer w;
  try {
    wire::ToWire(protocol::GoalRequest{id, goal}, &w);
  } catch (const std::invalid_argument& e) {
    throw RequestError(ErrorCode::kInvalidGoal, e.what());
  }
  std::lock_guard<std::mutex> lock(impl_->mu);
  if (impl_->goal_writer == 0) {
    auto qos = wire::MakeQos(Topic::kGoal, Endpoint::kWriter);
    const dds_entity_t writer = dds_create_writer(impl_->participant.handle(), impl_->goal_topic, qos.get(), nullptr);
    if (writer < 0) throw std::runtime_error("cannot create the goal writer: " + wire::DdsError(writer));
    impl_->goal_writer = writer;
    // Volatile: wait (within the timeout) for the server's goal reader, or the first goal is lost.
    const auto deadline = Clock_::now() + impl_->options.timeout;
    for (;;) {
      if (MatchedReaders(writer) > 0) break;
      if (Clock_::now() >= deadline)
        throw RequestError(ErrorCode::kTimeout, "no sleighd goal reader matched within " + Impl::Seconds(impl_->options.timeout));
      std::this_thread::sleep_for(milliseconds(5));
    }
  }
  const dds_return_t rc = dds_write(impl_->goal_writer, &w.sample);
  if (rc != DDS_RETCODE_OK) throw std::runtime_error("goal write failed: " + wire::DdsError(rc));
  dds_write_flush(impl_->goal_writer);
}

void Client::Torque(const std::string& id, double tau) { impl_->CallInstance(protocol::TorqueRequest{id, tau}); }

void Client::RegisterController(const std::string& id) {
  impl_->CallInstance(protocol::RegisterControllerRequest{id});
}

void Client::UnregisterController(const std::string& id) {
  impl_->CallInstance(protocol::UnregisterControllerRequest{id});
}

std::vector<std::string> Client::List() {
  if (!impl_->options.server.empty())
    return impl_->Call(protocol::ListRequest{}, impl_->options.server, impl_->Deadline()).ids;
  std::vector<std::string> ids;
  for (const auto& [name, more] : impl_->ListEach(impl_->Deadline())) ids.insert(ids.end(), more.begin(), more.end());
  return ids;
}

void Client::Pause(const std::string& server) { impl_->CallWorld(protocol::PauseRequest{}, server); }
void Client::Resume(const std::string& server) { impl_->CallWorld(protocol::ResumeRequest{}, server); }

uint64_t Client::Step(uint64_t ticks, const std::string& server) {
  if (ticks > 0xffffffffu) throw RequestError(ErrorCode::kBadRequest, "step: too many ticks");
  return impl_->CallWorld(protocol::StepRequest{ticks}, server).tick;
}

void Client::SetRate(const RateOptions& rate, const std::string& server) { impl_->CallWorld(rate, server); }

std::vector<InstanceInfo> Client::Catalogue() {
  const std::vector<std::string> ids = List();
  const auto deadline = Clock_::now() + impl_->options.timeout;
  for (;;) {
    std::map<std::string, InstanceInfo> now = impl_->CatalogueNow();
    std::vector<std::string> missing;
    for (const auto& id : ids)
      if (now.count(id) == 0) missing.push_back(id);
    if (missing.empty()) {
      std::vector<InstanceInfo> out;
      for (const auto& id : ids) {
        out.push_back(now[id]);
        now.erase(id);
      }
      for (auto& [id, info] : now) out.push_back(std::move(info));
      return out;
    }
    if (Clock_::now() >= deadline) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
      throw RequestError(ErrorCode::kTimeout, "sleigh/instances lacks " + list + " after " + Impl::Seconds(impl_->options.timeout));
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
}

std::optional<InstanceInfo> Client::Info(const std::string& id, milliseconds wait) {
  const auto deadline = Clock_::now() + wait;
  for (;;) {
    auto now = impl_->CatalogueNow();
    const auto it = now.find(id);
    if (it != now.end()) return it->second;
    if (Clock_::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(milliseconds(10));
  }
}

std::vector<InstanceInfo> Client::CatalogueNow() {
  std::vector<InstanceInfo> out;
  for (auto& [id, info] : impl_->CatalogueNow()) out.push_back(std::move(info));
  return out;
}

template <class T>
std::unique_ptr<Stream<T>> Client::Subscribe(int depth) {
  return impl_->Subscribe<T>(depth, DataOf<T>(""));
}
// Subscribe<T> for every type of protocol::Streams, instantiated and emitted here where it is
// defined (an object with external linkage holds their addresses): a new stream type needs
// nothing in this file.
template <class... T>
constexpr auto SubscribeEach(std::tuple<T...>*) {
  return std::make_tuple(&Client::Subscribe<T>...);
}
extern const auto kSubscribeEach = SubscribeEach(static_cast<protocol::Streams*>(nullptr));

std::unique_ptr<StateStream> Client::SubscribeState(const std::string& id, int depth) {
  return impl_->Subscribe<State>(depth, DataOf<State>(id));
}
std::unique_ptr<EventStream> Client::SubscribeEvents() { return Subscribe<Event>(); }
std::unique_ptr<ClockStream> Client::SubscribeClock(int depth) { return Subscribe<Clock>(depth); }
std::unique_ptr<ControllerStream> Client::SubscribeControllerStatus(const std::string& id) {
  return impl_->Subscribe<ControllerReport>(1, DataOf<ControllerReport>(id));
}

std::optional<ServerInfo> Client::Server(milliseconds wait) {
  const auto deadline = Clock_::now() + wait;
  for (;;) {
    const std::string want = server();
    const auto servers = impl_->ServersNow();
    if (!want.empty()) {
      if (const auto it = servers.find(want); it != servers.end()) return it->second;
    } else if (!servers.empty()) {
      return servers.begin()->second;
    }
    if (Clock_::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(milliseconds(10));
  }
}

std::vector<ServerInfo> Client::Servers(milliseconds wait) {
  const auto deadline = Clock_::now() + wait;
  for (;;) {
    std::vector<ServerInfo> out;
    for (auto& [name, info] : impl_->ServersNow())
      if (impl_->options.server.empty() || name == impl_->options.server) out.push_back(std::move(info));
    if (!out.empty() || Clock_::now() >= deadline) return out;
    std::this_thread::sleep_for(milliseconds(10));
  }
}

std::unique_ptr<TorqueWriter> Client::MakeTorqueWriter(const std::string& id, double lease_s) {
  CheckId(id);
  if (!(lease_s > 0.0 && lease_s < 3600.0))
    throw RequestError(ErrorCode::kInvalidParameter, "lease: must be in (0, 3600) s");
  auto impl = std::make_unique<TorqueWriter::Impl>();
  impl->id = id;
  impl->lease = lease_s;
  auto qos = wire::MakeQos(Topic::kTorque, Endpoint::kWriter, lease_s);
  impl->writer = dds_create_writer(impl_->participant.handle(), impl_->torque_topic, qos.get(), nullptr);
  if (impl->writer < 0) throw std::runtime_error("cannot create the torque writer: " + wire::DdsError(impl->writer));
  const dds_entity_t handle = impl->writer;
  auto writer = std::make_unique<TorqueWriter>(std::move(impl));
  const auto deadline = Clock_::now() + impl_->options.timeout;
  for (;;) {
    if (MatchedReaders(handle) > 0) return writer;
    if (Clock_::now() >= deadline)
      throw RequestError(ErrorCode::kTimeout, "no sleighd torque reader matched within " + Impl::Seconds(impl_->options.timeout));
    std::this_thread::sleep_for(milliseconds(5));
  }
}

}  // namespace sleigh::client
