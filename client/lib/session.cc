#include "session.h"

#include <algorithm>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "sleigh/wire/loan.h"
#include "sleigh/wire/translate.h"

namespace sleigh::client {

using std::chrono::milliseconds;
using wire::Endpoint;
using wire::Loan;

dds_duration_t Nanos(SteadyClock::duration d) {
  return std::max<dds_duration_t>(0,
                                  std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
}

dds_entity_t MakeReader(dds_entity_t pp, dds_entity_t topic, wire::Topic t, int depth) {
  auto qos = wire::MakeQos(t, Endpoint::kReader);
  if (depth > 1) dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  const dds_entity_t r = dds_create_reader(pp, topic, qos.get(), nullptr);
  if (r < 0)
    throw std::runtime_error(std::string("cannot create reader for ") + wire::TopicName(t) + ": " +
                             wire::DdsError(r));
  return r;
}

uint32_t MatchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  const dds_return_t rc = dds_get_publication_matched_status(writer, &st);
  if (rc != DDS_RETCODE_OK)
    throw std::runtime_error("cannot read a writer's matched status: " + wire::DdsError(rc));
  return st.current_count;
}

uint32_t MatchedWriters(dds_entity_t reader) {
  dds_subscription_matched_status_t st{};
  const dds_return_t rc = dds_get_subscription_matched_status(reader, &st);
  if (rc != DDS_RETCODE_OK)
    throw std::runtime_error("cannot read a reader's matched status: " + wire::DdsError(rc));
  return st.current_count;
}

std::string Seconds(milliseconds d) {
  return models::FormatValue(static_cast<double>(d.count()) / 1000.0) + " s";
}

Session::Session(ClientOptions options)
    : options_(std::move(options)),
      participant_(options_.domain, options_.dds_config, options_.security_dir),
      born_(SteadyClock::now()) {
  const dds_entity_t pp = participant();
  // With DDS Security, what this identity's role does not permit is refused here (the topic or
  // the endpoint): an observer has no request writer and no reply reader, and its requests fail
  // with the reason instead of the client failing to start.
  try {
    const dds_entity_t reply_topic = Topic(wire::Topic::kReply, &sleigh_Reply_desc);
    reply_reader_ = MakeReader(pp, reply_topic, wire::Topic::kReply);
  } catch (const std::runtime_error& e) {
    if (!participant_.secure()) throw;
    denied_[static_cast<int>(wire::Topic::kReply)] = e.what();
  }
  if (reply_reader_ != 0) {
    request_writer_ = MakeRequestWriter(wire::Topic::kRequest);
    admin_writer_ = MakeRequestWriter(wire::Topic::kAdmin);
  }
  const dds_entity_t any_writer = request_writer_ != 0 ? request_writer_ : admin_writer_;
  if (any_writer != 0) {
    dds_guid_t g;
    if (dds_get_guid(any_writer, &g) != DDS_RETCODE_OK)
      throw std::runtime_error("cannot read the writer GUID");
    std::copy(std::begin(g.v), std::end(g.v), guid_.begin());
    reply_waitset_ = dds_create_waitset(pp);
    const dds_entity_t cond = dds_create_readcondition(reply_reader_, DDS_ANY_STATE);
    if (reply_waitset_ < 0 || cond < 0 || dds_waitset_attach(reply_waitset_, cond, 0) < 0)
      throw std::runtime_error("cannot create the reply waitset");
  }
  const dds_entity_t catalogue = Topic(wire::Topic::kInstances, &sleigh_InstanceInfo_desc);
  catalogue_reader_ = MakeReader(pp, catalogue, wire::Topic::kInstances);
  servers_reader_ =
      MakeReader(pp, Topic(wire::Topic::kServers, &sleigh_ServerInfo_desc), wire::Topic::kServers);
}

dds_entity_t Session::MakeRequestWriter(wire::Topic t) {
  try {
    const dds_entity_t topic = Topic(t, &sleigh_Request_desc);
    auto wqos = wire::MakeQos(t, Endpoint::kWriter);
    const dds_entity_t w = dds_create_writer(participant(), topic, wqos.get(), nullptr);
    if (w < 0)
      throw std::runtime_error(std::string("cannot create the writer of ") + wire::TopicName(t) +
                               ": " + wire::DdsError(w));
    return w;
  } catch (const std::runtime_error& e) {
    if (!participant_.secure()) throw;
    denied_[static_cast<int>(t)] = e.what();
    return 0;
  }
}

dds_entity_t Session::Topic(wire::Topic topic, const dds_topic_descriptor_t* descriptor) {
  const auto i = static_cast<size_t>(topic);
  std::lock_guard<std::mutex> lock(topics_mu_);
  if (topics_[i] == 0) topics_[i] = wire::MakeTopic(participant(), topic, descriptor);
  return topics_[i];
}

protocol::Reply Session::Call(const protocol::Request& request, const std::string& target,
                              SteadyClock::time_point deadline) {
  wire::RequestBuffer body;
  try {
    wire::ToWire(request, &body);
  } catch (
      const std::invalid_argument& e) {  // the client checks bounds before; this is the last guard
    throw RequestError(ErrorCode::kBadRequest, e.what());
  }
  const wire::Topic topic = wire::RequestTopic(protocol::OpOf(request));
  const dds_entity_t writer = WriterFor(topic);
  if (writer == 0) {
    const std::string& why =
        denied_[static_cast<int>(reply_reader_ == 0 ? wire::Topic::kReply : topic)];
    throw RequestError(ErrorCode::kBadRequest,
                       std::string(protocol::ToString(protocol::OpOf(request))) +
                           " is not permitted to this identity by DDS Security (" + why + ")");
  }
  std::lock_guard<std::mutex> lock(call_mu_);
  if (connected_.count({topic, target}) == 0) Connect(topic, target, deadline);
  std::string key;
  if (protocol::OpOf(request) != protocol::Op::kList) key = std::exchange(next_key_, {});
  const uint64_t s = Send(writer, body.body, target, key);
  {
    std::lock_guard<std::mutex> last(last_mu_);
    last_server_ = target;
  }
  if (auto r = Await(s, target, deadline)) return *r;
  connected_.erase(
      {topic, target});  // the server may have been replaced: handshake again next time
  throw RequestError(ErrorCode::kTimeout, "no reply from sleighd '" + target + "' within " +
                                              Seconds(options_.timeout) + " (DDS domain " +
                                              std::to_string(options_.domain) + ")");
}

std::string Session::LastServer() const {
  std::lock_guard<std::mutex> lock(last_mu_);
  return last_server_;
}

uint64_t Session::Send(dds_entity_t writer, const sleigh_RequestBody& body,
                       const std::string& target, const std::string& key) {
  sleigh_Request r{};
  std::copy(guid_.begin(), guid_.end(), std::begin(r.client));
  r.seq = ++seq_;
  wire::CopyBounded(r.server, target);  // the other servers ignore it
  r.body = body;
  wire::CopyBounded(r.key, key);  // checked by Client::SetRequestKey
  const dds_return_t rc = dds_write(writer, &r);
  if (rc != DDS_RETCODE_OK)
    throw RequestError(ErrorCode::kInternal, "request write failed: " + wire::DdsError(rc));
  dds_write_flush(writer);  // in case the process turned write batching on
  return r.seq;
}

// The reply of `target` to `want`, or nullopt at the deadline. Replies to other clients, of
// other servers and stale ones are dropped. Throws RequestError for an error reply.
std::optional<protocol::Reply> Session::Await(uint64_t want, const std::string& target,
                                              SteadyClock::time_point deadline) {
  for (;;) {
    std::optional<protocol::Reply> result;
    std::optional<RequestError> error;
    void* buf[16] = {nullptr};
    dds_sample_info_t info[16];
    int n;
    while ((n = dds_take(reply_reader_, buf, info, 16, 16)) > 0) {
      const Loan loan(reply_reader_, buf, n);
      for (int i = 0; i < n; ++i) {
        const auto& r = *static_cast<const sleigh_Reply*>(buf[i]);
        if (!info[i].valid_data || r.seq != want ||
            !std::equal(guid_.begin(), guid_.end(), std::begin(r.client)))
          continue;
        if (target != r.server || result || error) continue;
        protocol::Reply reply = wire::FromWire(r);
        if (!reply.ok())
          error.emplace(reply.code, reply.message);
        else
          result = std::move(reply);
      }
    }
    if (error) throw *error;
    if (result) return result;
    const auto left = deadline - SteadyClock::now();
    if (left <= SteadyClock::duration::zero()) return std::nullopt;
    dds_waitset_wait(reply_waitset_, nullptr, 0, Nanos(left));
  }
}

// Waits until some server's reader of `topic` and reply writer are matched, then until `target`
// has answered one idempotent LIST sent on `topic`: only then is our reply reader known to its
// reply writer and our writer to its reader (a sample written before that would be lost, the
// topics are volatile).
void Session::Connect(wire::Topic topic, const std::string& target,
                      SteadyClock::time_point deadline) {
  const dds_entity_t writer = WriterFor(topic);
  const bool matched =
      WaitUntil([&] { return MatchedReaders(writer) > 0 && MatchedWriters(reply_reader_) > 0; },
                deadline, kStatusPoll);
  if (!matched) throw NoServerFound();
  wire::RequestBuffer ping;
  wire::ToWire(protocol::ListRequest{}, &ping);
  for (;;) {
    const uint64_t s = Send(writer, ping.body, target);
    const auto retry = std::min(deadline, SteadyClock::now() + milliseconds(200));
    if (Await(s, target, retry)) break;
    if (SteadyClock::now() >= deadline)
      throw RequestError(ErrorCode::kTimeout, "sleighd '" + target + "' on DDS domain " +
                                                  std::to_string(options_.domain) +
                                                  " did not answer within " +
                                                  Seconds(options_.timeout));
  }
  connected_.insert({topic, target});
}

routing::Catalogue Session::CatalogueNow() {
  routing::Catalogue out;
  std::vector<void*> buf(16384, nullptr);
  std::vector<dds_sample_info_t> info(buf.size());
  const uint32_t mask = DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE;
  const int n = dds_read_mask(catalogue_reader_, buf.data(), info.data(), buf.size(),
                              static_cast<uint32_t>(buf.size()), mask);
  const Loan loan(catalogue_reader_, buf.data(), n);
  for (int i = 0; i < n; ++i)
    if (info[i].valid_data) {
      InstanceInfo entry = wire::FromWire(*static_cast<const sleigh_InstanceInfo*>(buf[i]));
      if (options_.server.empty() || entry.server == options_.server)
        out[entry.id] = std::move(entry);
    }
  return out;
}

routing::Servers Session::ServersNow() {
  routing::Servers out;
  void* buf[64] = {nullptr};
  dds_sample_info_t info[64];
  const uint32_t mask = DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE;
  const int n = dds_read_mask(servers_reader_, buf, info, 64, 64, mask);
  const Loan loan(servers_reader_, buf, n);
  for (int i = 0; i < n; ++i)
    if (info[i].valid_data) {
      ServerInfo s = wire::FromWire(*static_cast<const sleigh_ServerInfo*>(buf[i]));
      out[s.name] = std::move(s);
    }
  return out;
}

// Alive ServerInfo writers matched by our reader: one per running server.
uint32_t Session::AliveServerWriters() {
  dds_liveliness_changed_status_t st{};
  if (dds_get_liveliness_changed_status(servers_reader_, &st) != DDS_RETCODE_OK) return 0;
  return static_cast<uint32_t>(st.alive_count);
}

routing::Servers Session::SettledServers(SteadyClock::time_point deadline) {
  routing::Servers servers;
  const bool settled = WaitUntil(
      [&] {
        servers = ServersNow();
        return !servers.empty() &&
               routing::Settled(SteadyClock::now() - born_, servers.size(), AliveServerWriters());
      },
      deadline, kSamplePoll);
  if (!settled && servers.empty()) throw NoServerFound();
  return servers;
}

bool Session::WaitUntil(const std::function<bool()>& ready, SteadyClock::time_point deadline,
                        milliseconds period) {
  for (;;) {
    if (ready()) return true;
    if (SteadyClock::now() >= deadline) return false;
    std::this_thread::sleep_for(period);
  }
}

RequestError Session::NoServerFound() const {
  return RequestError(ErrorCode::kTimeout, "no sleighd found on DDS domain " +
                                               std::to_string(options_.domain) + " within " +
                                               Seconds(options_.timeout));
}

}  // namespace sleigh::client
