// sleigh-replay's DDS side: a recording's state, clock, catalogue and events published again with
// the recorded timing, by writers with each topic's own QoS (wire::MakeQos: transient-local
// catalogue and events history, the catalogue lease asserted like a server's), so that sleighctl
// and every other client see the recorded servers as if they ran now.
//
// To a client the replay is those servers: it announces each on sleigh/servers (from its latest
// recorded clock and catalogue) and answers its requests: LIST with the ids in its catalogue at
// this point of the recording, everything else with BAD_REQUEST (a recording takes no commands).
//
// Timing: a message recorded at log time L is published at start + (L - L0) / rtf, L0 the first
// log time of the file; each pass of --loop starts again from the beginning with an empty
// catalogue (every entry of the pass before is disposed). Two threads: the caller's plays the
// file; the responder answers requests, asserts liveliness and publishes ServerInfo.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "sleigh/protocol/types.h"
#include "sleigh/record/mcap_reader.h"
#include "sleigh/wire/participant.h"

namespace sleigh::record {

struct ReplayTotals {
  uint64_t published = 0;  // samples written, disposes and unregisters included
  uint64_t skipped = 0;    // messages of channels that are not replayed (commands, requests, ...)
  uint64_t undecodable = 0;
  uint64_t passes = 0;
  double recorded_seconds = 0.0;  // span of one pass's log times [s]
};

class Replayer {
 public:
  // Opens the file and joins `domain`; throws std::runtime_error.
  Replayer(const std::string& path, int domain, double rtf);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  // Plays the file once (or until `stop` with `loop`).
  void Run(const std::atomic<bool>& stop, bool loop);
  const ReplayTotals& totals() const { return totals_; }
  McapReader& reader() { return reader_; }

 private:
  enum class Kind { kUnknown, kSkip, kState, kClock, kInstances, kDisposed, kNoWriters, kEvents };
  struct Server {
    std::vector<std::string> ids;  // the catalogue, in the order entries first appeared
    std::map<std::string, std::string> models;  // id -> model
    protocol::Clock clock;
  };
  Kind KindOf(uint16_t channel_id);
  void Publish(Kind kind, const McapMessage& m);
  void Catalogue(const protocol::InstanceInfo& entry, bool alive);
  Server& ServerNamed(const std::string& name);  // under mu_
  void DisposeAll();
  void Respond();
  void Answer(const void* request);
  void Announce();

  McapReader reader_;
  double rtf_;
  wire::Participant participant_;
  dds_entity_t state_ = 0, clock_ = 0, instances_ = 0, events_ = 0, servers_ = 0, reply_ = 0,
               request_ = 0, admin_ = 0;
  std::map<uint16_t, Kind> kinds_;
  ReplayTotals totals_;
  bool warned_ = false;

  std::mutex mu_;  // the servers, shared with the responder
  std::map<std::string, Server> servers_by_name_;
  bool announce_ = false;

  dds_entity_t wake_ = 0;  // guard condition: the responder's stop
  std::atomic<bool> stopping_{false};
  std::thread responder_;
};

}  // namespace sleigh::record
