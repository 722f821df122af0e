#include "replayer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "cdr.h"
#include "sleigh.h"
#include "sleigh/protocol/version.h"
#include "sleigh/record/recording.h"
#include "sleigh/wire/raw_enum.h"
#include "sleigh/wire/topics.h"
#include "sleigh/wire/translate.h"

namespace sleigh::record {
namespace {

using SteadyClock = std::chrono::steady_clock;
using wire::Endpoint;
using wire::Topic;

dds_entity_t MakeWriter(dds_entity_t pp, Topic t, const dds_topic_descriptor_t* desc) {
  const dds_entity_t topic = wire::MakeTopic(pp, t, desc);
  const wire::QosPtr qos = wire::MakeQos(t, Endpoint::kWriter);
  const dds_entity_t w = dds_create_writer(pp, topic, qos.get(), nullptr);
  if (w < 0)
    throw std::runtime_error(std::string("cannot create a writer of ") + wire::TopicName(t) + ": " +
                             wire::DdsError(w));
  return w;
}

void Check(dds_return_t rc, const char* what) {
  if (rc != DDS_RETCODE_OK)
    throw std::runtime_error(std::string("cannot ") + what + ": " + wire::DdsError(rc));
}

// The channel topic, and the IDL type its schema must name, of each replayed kind.
struct Replayed {
  const char* topic;
  const char* type;
};

constexpr const char* kReadOnly =
    "sleigh-replay: this server is a replay of a recording and takes no commands";

}  // namespace

Replayer::Replayer(const std::string& path, int domain, double rtf)
    : reader_(path), rtf_(rtf), participant_(domain) {
  const dds_entity_t pp = participant_.handle();
  state_ = MakeWriter(pp, Topic::kState, &sleigh_State_desc);
  clock_ = MakeWriter(pp, Topic::kClock, &sleigh_Clock_desc);
  instances_ = MakeWriter(pp, Topic::kInstances, &sleigh_InstanceInfo_desc);
  events_ = MakeWriter(pp, Topic::kEvents, &sleigh_Event_desc);
  servers_ = MakeWriter(pp, Topic::kServers, &sleigh_ServerInfo_desc);
  reply_ = MakeWriter(pp, Topic::kReply, &sleigh_Reply_desc);
  // Both request topics (wire::RequestTopic): spawn, kill and world control come on sleigh/admin
  // and are refused as read-only like every request but LIST.
  for (Topic t : {Topic::kRequest, Topic::kAdmin}) {
    const dds_entity_t request_topic = wire::MakeTopic(pp, t, &sleigh_Request_desc);
    const wire::QosPtr rq = wire::MakeQos(t, Endpoint::kReader);
    dds_entity_t& reader = t == Topic::kRequest ? request_ : admin_;
    reader = dds_create_reader(pp, request_topic, rq.get(), nullptr);
    if (reader < 0)
      throw std::runtime_error("cannot create the request reader: " + wire::DdsError(reader));
  }
  wake_ = dds_create_guardcondition(pp);
  if (wake_ < 0)
    throw std::runtime_error("cannot create a guard condition: " + wire::DdsError(wake_));
  responder_ = std::thread([this] { Respond(); });
}

Replayer::~Replayer() {
  stopping_ = true;
  dds_set_guardcondition(wake_, true);
  responder_.join();
}

Replayer::Kind Replayer::KindOf(uint16_t channel_id) {
  if (const auto it = kinds_.find(channel_id); it != kinds_.end()) return it->second;
  static const std::pair<Kind, Replayed> kReplayed[] = {
      {Kind::kState, {protocol::State::kTopic, "sleigh::State"}},
      {Kind::kClock, {protocol::Clock::kTopic, "sleigh::Clock"}},
      {Kind::kInstances, {protocol::InstanceInfo::kTopic, "sleigh::InstanceInfo"}},
      {Kind::kDisposed, {kInstancesDisposed, "sleigh::InstanceInfo"}},
      {Kind::kNoWriters, {kInstancesNoWriters, "sleigh::InstanceInfo"}},
      {Kind::kEvents, {protocol::Event::kTopic, "sleigh::Event"}},
  };
  Kind kind = Kind::kUnknown;
  if (const auto c = reader_.channels().find(channel_id); c != reader_.channels().end()) {
    kind = Kind::kSkip;
    const auto s = reader_.schemas().find(c->second.schema_id);
    for (const auto& [k, r] : kReplayed)
      if (c->second.topic == r.topic && c->second.message_encoding == "cdr" &&
          s != reader_.schemas().end() && s->second.name == r.type)
        kind = k;
  }
  kinds_[channel_id] = kind;
  return kind;
}

Replayer::Server& Replayer::ServerNamed(const std::string& name) {
  auto [it, fresh] = servers_by_name_.try_emplace(name);
  if (fresh) announce_ = true;
  return it->second;
}

void Replayer::Catalogue(const protocol::InstanceInfo& entry, bool alive) {
  std::lock_guard<std::mutex> lock(mu_);
  Server& s = ServerNamed(entry.server);
  const auto it = std::find(s.ids.begin(), s.ids.end(), entry.id);
  if (alive && it == s.ids.end()) s.ids.push_back(entry.id);
  if (!alive && it != s.ids.end()) s.ids.erase(it);
  if (alive)
    s.models[entry.id] = entry.model;
  else
    s.models.erase(entry.id);
}

void Replayer::Publish(Kind kind, const McapMessage& m) {
  switch (kind) {
    case Kind::kUnknown:
    case Kind::kSkip:
      ++totals_.skipped;
      return;
    case Kind::kState: {
      CdrSample<sleigh_State> s(sleigh_State_desc, m.data, m.size);
      Check(dds_write(state_, &s.get()), "write a state");
      break;
    }
    case Kind::kClock: {
      CdrSample<sleigh_Clock> s(sleigh_Clock_desc, m.data, m.size);
      Check(dds_write(clock_, &s.get()), "write a clock");
      const protocol::Clock c = wire::FromWire(s.get());
      std::lock_guard<std::mutex> lock(mu_);
      ServerNamed(c.server).clock = c;
      break;
    }
    case Kind::kInstances:
    case Kind::kDisposed:
    case Kind::kNoWriters: {
      CdrSample<sleigh_InstanceInfo> s(sleigh_InstanceInfo_desc, m.data, m.size);
      if (kind == Kind::kInstances)
        Check(dds_write(instances_, &s.get()), "write a catalogue entry");
      else if (kind == Kind::kDisposed)
        Check(dds_dispose(instances_, &s.get()), "dispose a catalogue entry");
      else
        Check(dds_unregister_instance(instances_, &s.get()), "unregister a catalogue entry");
      Catalogue(wire::FromWire(s.get()), kind == Kind::kInstances);
      break;
    }
    case Kind::kEvents: {
      CdrSample<sleigh_Event> s(sleigh_Event_desc, m.data, m.size);
      Check(dds_write(events_, &s.get()), "write an event");
      std::lock_guard<std::mutex> lock(mu_);
      ServerNamed(s.get().server);
      break;
    }
  }
  ++totals_.published;
}

void Replayer::DisposeAll() {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& [name, server] : servers_by_name_) {
    for (const std::string& id : server.ids) {
      sleigh_InstanceInfo key{};
      wire::CopyBounded(key.id, id);
      Check(dds_dispose(instances_, &key), "dispose a catalogue entry");
    }
    server.ids.clear();
    server.models.clear();
  }
}

void Replayer::Run(const std::atomic<bool>& stop, bool loop) {
  auto sleep_until = [&](SteadyClock::time_point t) {
    while (!stop && SteadyClock::now() < t)
      std::this_thread::sleep_for(
          std::min<SteadyClock::duration>(t - SteadyClock::now(), std::chrono::milliseconds(100)));
  };
  do {
    if (totals_.passes > 0) {
      DisposeAll();
      reader_.Rewind();
    }
    const auto start = SteadyClock::now();
    uint64_t first = 0, last = 0;
    bool any = false;
    while (!stop) {
      const auto m = reader_.Next();
      if (!m) break;
      if (!any) first = m->log_time;
      any = true;
      last = std::max(last, m->log_time);
      const double offset =
          static_cast<double>(m->log_time > first ? m->log_time - first : 0) * 1e-9 / rtf_;
      sleep_until(start + std::chrono::duration_cast<SteadyClock::duration>(
                              std::chrono::duration<double>(offset)));
      if (stop) break;
      try {
        Publish(KindOf(m->channel_id), *m);
      } catch (const CdrError& e) {
        ++totals_.undecodable;
        if (!warned_)
          std::fprintf(stderr, "sleigh-replay: warning: skipping undecodable messages: %s\n",
                       e.what());
        warned_ = true;
      }
    }
    totals_.recorded_seconds = static_cast<double>(last - first) * 1e-9;
    ++totals_.passes;
    if (!any) break;  // nothing to loop over
  } while (loop && !stop);
}

// ---------------------------------------------------------------------------------------------
// The responder: requests, the catalogue lease, ServerInfo.

void Replayer::Respond() {
  const dds_entity_t pp = participant_.handle();
  const dds_entity_t ws = dds_create_waitset(pp);
  for (dds_entity_t reader : {request_, admin_})
    dds_waitset_attach(ws, dds_create_readcondition(reader, DDS_ANY_STATE), 0);
  dds_waitset_attach(ws, wake_, 0);
  const auto assert_period = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(wire::kCatalogueAssertPeriod));
  auto next_assert = SteadyClock::now(), next_info = SteadyClock::now();
  while (!stopping_) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(50));
    void* buf[16] = {nullptr};
    dds_sample_info_t info[16];
    int n;
    for (dds_entity_t reader : {request_, admin_})
      while ((n = dds_take(reader, buf, info, 16, 16)) > 0) {
        for (int i = 0; i < n; ++i)
          if (info[i].valid_data) Answer(buf[i]);
        dds_return_loan(reader, buf, n);
      }
    const auto now = SteadyClock::now();
    if (now >= next_assert) {
      dds_assert_liveliness(
          pp);  // the catalogue and ServerInfo writers' MANUAL_BY_PARTICIPANT lease
      next_assert = now + assert_period;
    }
    bool announce;
    {
      std::lock_guard<std::mutex> lock(mu_);
      announce = announce_ || now >= next_info;
      announce_ = false;
    }
    if (announce) {
      Announce();
      next_info = now + std::chrono::seconds(1);  // like a server: about once a second
    }
  }
  dds_delete(ws);
}

void Replayer::Answer(const void* sample) {
  const auto& r = *static_cast<const sleigh_Request*>(sample);
  std::vector<protocol::Reply> replies;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& [name, server] : servers_by_name_) {
      if (r.server[0] != '\0' && name != r.server) continue;  // addressed to another server
      protocol::Reply reply;
      reply.server = name;
      reply.op = static_cast<protocol::Op>(wire::RawEnum(r.body._d));
      reply.tick = server.clock.tick;
      reply.sim_time = server.clock.sim_time;
      if (wire::RawEnum(r.body._d) == sleigh_OP_LIST) {
        reply.ids = server.ids;
      } else {
        reply.code = protocol::ErrorCode::kBadRequest;
        reply.message = kReadOnly;
      }
      replies.push_back(std::move(reply));
    }
  }
  for (const protocol::Reply& reply : replies) {
    wire::ReplyBuffer b;
    wire::ToWire(reply, &b);
    std::memcpy(b.sample.client, r.client, sizeof r.client);
    b.sample.seq = r.seq;
    dds_write(reply_, &b.sample);
  }
}

void Replayer::Announce() {
  std::vector<protocol::ServerInfo> infos;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& [name, server] : servers_by_name_) {
      if (name.empty()) continue;
      protocol::ServerInfo s;
      s.name = name;
      s.version = std::string(protocol::kVersion) + " replay";
      s.instances = s.capacity = static_cast<uint32_t>(server.ids.size());
      s.rate_hz = server.clock.rate_hz;
      s.rtf = server.clock.rtf;
      s.paused = server.clock.paused;
      s.as_fast_as_possible = server.clock.as_fast_as_possible;
      s.ticks = server.clock.tick;
      s.missed_ticks = server.clock.missed_ticks;
      s.time_mode = s.as_fast_as_possible ? protocol::TimeMode::kAsFastAsPossible
                                          : protocol::TimeMode::kRealtime;
      std::set<std::string> models;
      for (const auto& [id, model] : server.models) models.insert(model);
      s.models.assign(models.begin(), models.end());
      infos.push_back(std::move(s));
    }
  }
  for (const protocol::ServerInfo& s : infos) {
    wire::WireBuffer<protocol::ServerInfo> b;
    wire::ToWire(s, &b);
    dds_write(servers_, &b.sample);
  }
}

}  // namespace sleigh::record
