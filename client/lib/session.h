// The client's DDS session: the participant, the topic entities, request/reply with the servers,
// the readers of the catalogue and of sleigh/servers, and the one helper through which every
// wait for a polled condition goes. Private to libsleigh_client.
#pragma once

#include <dds/dds.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "routing.h"
#include "sleigh/client/client.h"
#include "sleigh/protocol/requests.h"
#include "sleigh/wire/participant.h"
#include "sleigh/wire/topics.h"

namespace sleigh::client {

using SteadyClock = std::chrono::steady_clock;

// Poll periods of Session::WaitUntil: a DDS status (matched endpoints) and a reader's samples
// (the catalogue, sleigh/servers).
inline constexpr std::chrono::milliseconds kStatusPoll{5};
inline constexpr std::chrono::milliseconds kSamplePoll{10};

// A wait time for DDS [ns], 0 for a time already past.
dds_duration_t Nanos(SteadyClock::duration d);

// A reader of `topic` (entity `topic_entity`) with the topic's QoS, keeping `depth` samples per
// instance (<= 1: the topic's own history). Throws std::runtime_error naming the topic.
dds_entity_t MakeReader(dds_entity_t participant, dds_entity_t topic_entity, wire::Topic topic,
                        int depth = 0);

// How many readers a writer matches / writers a reader matches now. Throws std::runtime_error
// when DDS cannot tell (the status would otherwise be read uninitialised).
uint32_t MatchedReaders(dds_entity_t writer);
uint32_t MatchedWriters(dds_entity_t reader);

// "1.5 s": a timeout as the messages give it.
std::string Seconds(std::chrono::milliseconds d);

class Session {
 public:
  // Joins options.domain and makes the request writer, the reply reader and the transient-local
  // readers of the catalogue and the servers (made now, so the fleet and the servers are known
  // by first use). Throws std::runtime_error when DDS refuses.
  explicit Session(ClientOptions options);
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const ClientOptions& options() const { return options_; }
  dds_entity_t participant() const { return participant_.handle(); }
  // The entity of `topic` (IDL type `descriptor`), made on first use. Thread-safe.
  dds_entity_t Topic(wire::Topic topic, const dds_topic_descriptor_t* descriptor);
  // now + ClientOptions::timeout: the deadline of one request.
  SteadyClock::time_point Deadline() const { return SteadyClock::now() + options_.timeout; }

  // Sends `request` to the server `target` (handshaking first if it has not answered us yet) and
  // waits for its reply. One request at a time. Throws RequestError: the server's error reply,
  // kTimeout without one, kBadRequest for a request the wire cannot carry.
  protocol::Reply Call(const protocol::Request& request, const std::string& target,
                       SteadyClock::time_point deadline);
  // False for an identity DDS Security does not let send requests (the observer role).
  bool CanRequest() const { return request_writer_ != 0; }
  // The next Call other than a list carries this idempotency key (Client::SetRequestKey).
  void SetNextKey(std::string key) {
    std::lock_guard<std::mutex> lock(call_mu_);
    next_key_ = std::move(key);
  }
  // The server the latest Call went to; empty before the first.
  std::string LastServer() const;

  // Alive catalogue entries the reader holds now: every server's, or only those of
  // ClientOptions::server when it is set.
  routing::Catalogue CatalogueNow();
  // The servers alive on sleigh/servers now (a server that died leaves one catalogue lease after
  // its last liveliness assertion).
  routing::Servers ServersNow();
  // The servers, for a choice among them: at least one, and a settled view (routing::Settled).
  // Waits until `deadline` for that; throws RequestError(kTimeout) only when no server was seen
  // at all (past the deadline an unsettled view is returned).
  routing::Servers SettledServers(SteadyClock::time_point deadline);

  // The one place the client waits for a condition it polls (matched endpoints, the catalogue,
  // the servers): evaluates `ready` every `period` until it returns true (then true) or until it
  // was false at or after `deadline` (then false). `ready` is evaluated at least once. A member,
  // so that waiting on a DDS condition of the session's participant instead of sleeping changes
  // no caller.
  bool WaitUntil(const std::function<bool()>& ready, SteadyClock::time_point deadline,
                 std::chrono::milliseconds period);

  // "no sleighd found on DDS domain 7 within 3 s"
  RequestError NoServerFound() const;

 private:
  // A request writer on `topic` (sleigh/request or sleigh/admin); 0 when DDS Security does not
  // permit it (then denied_[topic] says why).
  dds_entity_t MakeRequestWriter(wire::Topic topic);
  dds_entity_t WriterFor(wire::Topic topic) const {
    return topic == wire::Topic::kAdmin ? admin_writer_ : request_writer_;
  }
  uint64_t Send(dds_entity_t writer, const sleigh_RequestBody& body, const std::string& target,
                const std::string& key = "");
  std::optional<protocol::Reply> Await(uint64_t want, const std::string& target,
                                       SteadyClock::time_point deadline);
  void Connect(wire::Topic topic, const std::string& target, SteadyClock::time_point deadline);
  uint32_t AliveServerWriters();

  const ClientOptions options_;
  wire::Participant participant_;
  const SteadyClock::time_point born_;  // when this client joined the domain
  std::mutex topics_mu_;
  dds_entity_t topics_[wire::kTopicCount] = {};  // by wire::Topic, made on first use (topics_mu_)
  // Requests on instances and fleet/world control go on two topics (wire::RequestTopic), from one
  // writer each; the `client` field of both carries guid_.
  dds_entity_t request_writer_ = 0, admin_writer_ = 0, reply_reader_ = 0, reply_waitset_ = 0;
  std::string denied_[wire::kTopicCount];  // why DDS Security refused that topic's writer/reader
  dds_entity_t catalogue_reader_ = 0, servers_reader_ = 0;
  std::array<uint8_t, 16> guid_{};  // of the request writer: how the servers address our replies
  std::mutex call_mu_;              // one request at a time: seq_, connected_
  uint64_t seq_ = 0;
  std::string next_key_;  // (call_mu_) for the next request other than a list
  std::set<std::pair<wire::Topic, std::string>>
      connected_;               // (topic, server) that answered our handshake
  mutable std::mutex last_mu_;  // not call_mu_: a request may hold that for seconds
  std::string last_server_;     // (last_mu_)
};

}  // namespace sleigh::client
